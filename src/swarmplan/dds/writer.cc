#include "swarmplan/dds/writer.h"

#include <fmt/format.h>

#include "swarmplan/dds/dds_error.h"

namespace swarmplan::dds {

Writer::Writer(const Participant& participant, const Topic& topic, const Qos& qos) {
  writer_ = Entity(
      checkEntity(dds_create_writer(participant.handle(), topic.handle(), qos.get(), nullptr),
                  fmt::format("create writer on topic '{}'", topic.name())));
}

dds_return_t Writer::write(const void* sample) { return dds_write(writer_.handle(), sample); }

std::size_t Writer::matchedReaders() const {
  dds_publication_matched_status_t status{};
  if (dds_get_publication_matched_status(writer_.handle(), &status) != DDS_RETCODE_OK) return 0;
  return status.current_count;
}

}  // namespace swarmplan::dds
