// Which DDS participants claim each drone id (dds_transport.h, docs/design.md "A drone that
// lies"): a second process publishing as a drone, with its credentials or on an unsecured
// domain, shows as two participants whose samples for that id take turns. A drone restarted
// under a new participant does not: its old one falls silent.
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

namespace swarmplan::dds {

/// A participant's GUID as 32 lowercase hex digits (how an agent tells its launcher which
/// participant is its own: the launcher pins the drone to it, DdsTransport::pinParticipant).
std::string guidHex(const dds_guid_t& g);

class WriterClaims {
 public:
  /// A sample claiming drone `id` from `publication`, matched on `reader`. True the first time
  /// this makes `id` contested: a participant it had switched away from claims it again.
  bool observe(dds_entity_t reader, dds_instance_handle_t publication, int id);
  /// Switches of the claiming participant, over all ids.
  [[nodiscard]] std::uint64_t switches() const { return switches_; }
  /// The participant of a writer matched on `reader` (nullopt: not matched, or no longer).
  std::optional<dds_guid_t> participantOf(dds_entity_t reader, dds_instance_handle_t publication);

 private:
  struct Claim {
    std::vector<dds_guid_t> seen;  // every participant that claimed the id
    std::size_t last = 0;          // index in seen of the latest one
    bool contested = false;
  };

  std::unordered_map<dds_instance_handle_t, dds_guid_t> participant_;  // known writers
  std::map<int, Claim> claims_;
  std::uint64_t switches_ = 0;
};

}  // namespace swarmplan::dds
