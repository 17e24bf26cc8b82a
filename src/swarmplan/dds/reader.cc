#include "swarmplan/dds/reader.h"

#include <fmt/format.h>

#include "swarmplan/dds/dds_error.h"

namespace swarmplan::dds {

Reader::Reader(const Participant& participant, const Topic& topic, const Qos& qos) {
  reader_ = Entity(
      checkEntity(dds_create_reader(participant.handle(), topic.handle(), qos.get(), nullptr),
                  fmt::format("create reader on topic '{}'", topic.name())));
  condition_ = Entity(checkEntity(dds_create_readcondition(reader_.handle(), DDS_ANY_STATE),
                                  fmt::format("create read condition on '{}'", topic.name())));
}

std::size_t Reader::matchedWriters() const {
  dds_subscription_matched_status_t status{};
  if (dds_get_subscription_matched_status(reader_.handle(), &status) != DDS_RETCODE_OK) return 0;
  return status.current_count;
}

}  // namespace swarmplan::dds
