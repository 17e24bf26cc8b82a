#include "swarmplan/dds/participant.h"

#include <fmt/format.h>

#include "swarmplan/common/check.h"
#include "swarmplan/dds/dds_error.h"
#include "swarmplan/dds/qos.h"
#include "swarmplan/dds/security.h"

namespace swarmplan::dds {

namespace {

/// The participant's QoS: Cyclone's defaults, plus the dds.sec.* properties when secured.
Qos participantQos(const ParticipantSecurity& sec) {
  Qos q;
  if (!sec.enabled()) return q;
  SP_CHECK(!sec.identity.empty(), "a secured participant needs an identity ({})", sec.dir);
  for (const auto& [name, value] : securityProperties(sec.dir, sec.identity)) {
    q.property(name, value);
  }
  return q;
}

}  // namespace

Participant::Participant(const ParticipantOptions& options)
    : domain_id_(options.domain_id), security_(options.security) {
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
  const Qos qos = participantQos(security_);
  participant_ = Entity(checkEntity(
      dds_create_participant(domain, security_.enabled() ? qos.get() : nullptr, nullptr),
      fmt::format("create participant on domain {}{}{}", options.domain_id,
                  options.config.empty() ? " (configuration from CYCLONEDDS_URI)" : "",
                  security_.enabled()
                      ? fmt::format(" with DDS Security as '{}' from {} (Cyclone logs why the "
                                    "security plugins refused to stderr)",
                                    security_.identity, security_.dir)
                      : std::string())));
}

std::string Participant::publishPartition() const {
  return security_.enabled() ? security_.identity : std::string();
}

std::string Participant::subscribePartition() const {
  return security_.enabled() ? std::string(kDronePartitionPattern) : std::string();
}

Participant::~Participant() {
  participant_.reset();
  domain_.reset();
}

}  // namespace swarmplan::dds
