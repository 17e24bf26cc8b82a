// A DDS data writer. Setup throws DdsError; write() never throws (it returns Cyclone's code).
#pragma once

#include <dds/dds.h>

#include <cstddef>

#include "swarmplan/dds/entity.h"
#include "swarmplan/dds/participant.h"
#include "swarmplan/dds/qos.h"
#include "swarmplan/dds/topic.h"

namespace swarmplan::dds {

class Writer {
 public:
  Writer(const Participant& participant, const Topic& topic, const Qos& qos);

  /// Publishes one sample of the topic's generated C type. DDS_RETCODE_OK or the failure
  /// (e.g. DDS_RETCODE_BAD_PARAMETER for a sequence longer than its IDL bound).
  dds_return_t write(const void* sample);
  /// Readers currently matched (local and remote).
  [[nodiscard]] std::size_t matchedReaders() const;

  [[nodiscard]] dds_entity_t handle() const { return writer_.handle(); }

 private:
  Entity writer_;
};

}  // namespace swarmplan::dds
