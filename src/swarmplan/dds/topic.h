// A named, typed DDS topic of a participant. `descriptor` is the idlc-generated
// <type>_desc; its type name (m_typename) is what remote readers match on.
#pragma once

#include <dds/dds.h>

#include <string>

#include "swarmplan/dds/entity.h"
#include "swarmplan/dds/participant.h"
#include "swarmplan/dds/qos.h"

namespace swarmplan::dds {

class Topic {
 public:
  /// Throws DdsError (e.g. same name already created with another type).
  Topic(const Participant& participant, const dds_topic_descriptor_t& descriptor,
        const std::string& name, const Qos& qos);

  [[nodiscard]] dds_entity_t handle() const { return topic_.handle(); }
  [[nodiscard]] const std::string& name() const { return name_; }

 private:
  Entity topic_;
  std::string name_;
};

}  // namespace swarmplan::dds
