// DDS Security (OMG DDS Security 1.1 builtin plugins, as shipped with Cyclone DDS) for the swarm:
// every participant authenticates with a certificate of the swarm CA, and its signed permissions
// say where it may publish. Files: `swarmplan security init` (security_credentials.h).
//
// Binding a drone's agent_id to its authenticated identity: identity NAME ("drone_<id>", or
// "recorder" for the launcher's listener) publishes only on the DDS partition NAME (its
// permissions grant nothing else, so Cyclone refuses to create a writer elsewhere, locally and
// at every remote participant) and subscribes on "drone_*". A reader takes a sample's sender
// from the partition of the matched publication that wrote it (SenderIdentity) and the
// transport rejects a sample whose agent_id is not that drone's. Participants without
// credentials are not admitted at all (governance: allow_unauthenticated_participants false).
//
// Directory layout (DIR):
//   DIR/ca.pem, DIR/ca_key.pem     the swarm CA (identity CA and permissions CA in one)
//   DIR/governance.xml, .p7s       governance, S/MIME signed by the CA (.p7s is what DDS reads)
//   DIR/NAME/cert.pem, key.pem     the identity's certificate (subject CN=NAME,O=swarmplan)
//   DIR/NAME/permissions.xml, .p7s its permissions, signed by the CA
#pragma once

#include <dds/dds.h>

#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

namespace swarmplan::dds {

inline constexpr const char* kDronePartitionPrefix = "drone_";
inline constexpr const char* kDronePartitionPattern = "drone_*";
inline constexpr const char* kRecorderIdentity = "recorder";

/// "drone_<id>": a drone's identity name and the only partition it may publish on.
[[nodiscard]] std::string droneIdentity(int id);
/// The drone id a partition (or identity) name "drone_<digits>" stands for; nullopt otherwise.
[[nodiscard]] std::optional<int> droneIdFromPartition(std::string_view name);

/// The files of one identity in a credentials directory (see above).
struct SecurityFiles {
  std::string ca;
  std::string governance;
  std::string certificate;
  std::string private_key;
  std::string permissions;
};
[[nodiscard]] SecurityFiles securityFiles(const std::string& dir, const std::string& identity);

/// Where Cyclone's security plugins (libdds_security_{auth,ac,crypto}.so) are:
/// $SWARMPLAN_DDS_SECURITY_LIB_DIR when set, else the directory of the loaded libddsc or its
/// subdirectory libddsc0debian (Debian's package puts them there, off the loader's path) when
/// they are found there, else "" (Cyclone then dlopens the bare names).
[[nodiscard]] std::string securityPluginDir();

/// The participant QoS properties (dds.sec.*) that make Cyclone load the builtin
/// authentication, access control and crypto plugins with `identity`'s files in `dir`.
/// Throws UsageError naming the first missing file (run `swarmplan security init`).
[[nodiscard]] std::vector<std::pair<std::string, std::string>> securityProperties(
    const std::string& dir, const std::string& identity);

/// The sender of a received sample, from the partition of the matched publication that wrote
/// it (dds_get_matched_publication_data), cached per publication handle. Not thread-safe.
class SenderIdentity {
 public:
  /// The drone id of the publication's partition; nullopt when the writer is unknown to the
  /// reader or its partition is not exactly one "drone_<id>".
  std::optional<int> droneId(dds_entity_t reader, dds_instance_handle_t publication);

 private:
  std::unordered_map<dds_instance_handle_t, std::optional<int>> cache_;
};

}  // namespace swarmplan::dds
