#include "swarmplan/dds/participant.h"

#include <fmt/format.h>

#include "swarmplan/common/check.h"
#include "swarmplan/dds/dds_error.h"

namespace swarmplan::dds {

Participant::Participant(const ParticipantOptions& options) : domain_id_(options.domain_id) {
  SP_CHECK(options.domain_id >= 0 && options.domain_id <= 230,
           "domain id must be in 0..230, got {}", options.domain_id);
  const auto domain = static_cast<dds_domainid_t>(options.domain_id);
  if (!options.config.empty()) {
    const dds_entity_t d = dds_create_domain(domain, options.config.c_str());
    if (d == DDS_RETCODE_PRECONDITION_NOT_MET) {
      throw DdsError(fmt::format("create domain {} with an explicit config (the domain already "
                                 "exists in this process; join it with an empty config)",
                                 options.domain_id),
                     d);
    }
    domain_ = Entity(checkEntity(
        d, fmt::format("create domain {} with config '{}' (Cyclone logs the rejected element "
                       "to stderr)",
                       options.domain_id, options.config)));
  }
  participant_ = Entity(checkEntity(
      dds_create_participant(domain, nullptr, nullptr),
      fmt::format("create participant on domain {}{}", options.domain_id,
                  options.config.empty() ? " (configuration from CYCLONEDDS_URI)" : "")));
}

Participant::~Participant() {
  participant_.reset();
  domain_.reset();
}

}  // namespace swarmplan::dds
