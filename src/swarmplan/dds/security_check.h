// The check of a credentials directory (security.h's layout) before anything flies: what DDS
// Security's builtin plugins would refuse when a participant is created, found up front with
// OpenSSL's libcrypto and said in words, so that `swarmplan launch` refuses the whole swarm
// (naming the drone and why) instead of flying without the drone whose credentials are bad.
//
// Shared files: DIR/ca.pem a CA certificate that is valid now; DIR/governance.p7s S/MIME signed
// by it, with a domain rule for the domain. Per identity NAME: DIR/NAME/cert.pem signed by the CA,
// valid now (not expired, not yet valid) and for subject CN=NAME; DIR/NAME/key.pem a readable
// private key that is the certificate's; DIR/NAME/permissions.p7s S/MIME signed by the CA, with a
// grant for the certificate's subject that is valid now and allows the domain.
#pragma once

#include <ctime>
#include <string>
#include <vector>

namespace swarmplan::dds {

/// One thing wrong with the credentials.
struct CredentialProblem {
  std::string identity;  ///< "drone_0", "recorder"; "" for the shared files (CA, governance)
  std::string reason;    ///< the file and what is wrong with it
};

/// Every problem of `identities`' credentials in `dir` for DDS domain `domain` at time `now`
/// (the shared files' first; none: the plugins will accept them, as far as files tell).
[[nodiscard]] std::vector<CredentialProblem> checkCredentials(
    const std::string& dir, const std::vector<std::string>& identities, int domain,
    std::time_t now = std::time(nullptr));

/// "drone 0" for drone_0, "the recorder", "the swarm" for "" (shared files), else the name.
[[nodiscard]] std::string identityLabel(const std::string& identity);

/// Throws UsageError listing every problem, one per line ("  drone 0: DIR/drone_0/cert.pem:
/// expired on ..."), after `what` (e.g. "launch --security DIR: refused, nothing was started").
void requireValidCredentials(const std::string& dir, const std::vector<std::string>& identities,
                             int domain, const std::string& what);

}  // namespace swarmplan::dds
