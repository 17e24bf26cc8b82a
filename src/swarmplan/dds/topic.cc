#include "swarmplan/dds/topic.h"

#include <fmt/format.h>

#include "swarmplan/dds/dds_error.h"

namespace swarmplan::dds {

Topic::Topic(const Participant& participant, const dds_topic_descriptor_t& descriptor,
             const std::string& name, const Qos& qos)
    : name_(name) {
  topic_ = Entity(checkEntity(
      dds_create_topic(participant.handle(), &descriptor, name.c_str(), qos.get(), nullptr),
      fmt::format("create topic '{}' of type {}", name, descriptor.m_typename)));
}

}  // namespace swarmplan::dds
