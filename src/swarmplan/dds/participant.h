// A DDS domain participant: one per drone process (one per agent).
//
// Configuration, in order of precedence:
//  - ParticipantOptions::config non-empty: the domain is created explicitly with it
//    (dds_create_domain): an XML fragment ("<General>...</General>" or a whole
//    "<CycloneDDS>...</CycloneDDS>") and/or "file:///abs/path.xml", comma separated, exactly like
//    CYCLONEDDS_URI. The participant then owns the domain. Cyclone accepts only one explicit
//    configuration per domain id and process: creating a second configured participant on a
//    domain that already exists in this process throws (create it with an empty config instead,
//    it joins the existing domain).
//  - config empty: the domain is created implicitly with the configuration named by the
//    CYCLONEDDS_URI environment variable (Cyclone's defaults when unset), or joined if it already
//    exists in this process.
// Cyclone rejects unknown configuration elements and logs the offending line to stderr; the
// exception then points there.
#pragma once

#include <dds/dds.h>

#include <string>

#include "swarmplan/dds/entity.h"

namespace swarmplan::dds {

/// DDS Security (security.h): the credentials directory of `swarmplan security init` and the
/// identity this participant authenticates as ("drone_<id>", "recorder"). Off when dir is empty.
struct ParticipantSecurity {
  std::string dir;
  std::string identity;
  [[nodiscard]] bool enabled() const { return !dir.empty(); }
};

struct ParticipantOptions {
  /// DDS domain id, 0..230 (the port numbers of higher ids overflow 16 bits).
  int domain_id = 0;
  /// Explicit Cyclone configuration (see above); empty: CYCLONEDDS_URI.
  std::string config;
  /// Secured participant: the dds.sec.* properties on its QoS (Cyclone loads the builtin
  /// plugins), its writers on partition `identity`, its readers on drone_* checking senders.
  ParticipantSecurity security;
};

class Participant {
 public:
  /// Throws DdsError when Cyclone refuses the configuration or the participant.
  explicit Participant(const ParticipantOptions& options = {});
  ~Participant();
  Participant(Participant&&) noexcept = default;
  Participant& operator=(Participant&&) noexcept = default;

  [[nodiscard]] dds_entity_t handle() const { return participant_.handle(); }
  [[nodiscard]] int domainId() const { return domain_id_; }
  [[nodiscard]] const ParticipantSecurity& security() const { return security_; }
  /// The partition this participant's writers use: its identity when secured, else "" (the
  /// default partition).
  [[nodiscard]] std::string publishPartition() const;
  /// The partition (pattern) its readers use: drone_* when secured, else "".
  [[nodiscard]] std::string subscribePartition() const;

 private:
  Entity domain_;  // set when this participant created the domain with an explicit config
  Entity participant_;
  int domain_id_ = 0;
  ParticipantSecurity security_;
};

}  // namespace swarmplan::dds
