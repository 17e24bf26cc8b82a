// The swarm's DDS Security credentials (`swarmplan security init`): a CA, one certificate and
// key per identity, signed governance and signed permissions per identity (layout: security.h).
// Keys and certificates are made by the `openssl` command (Debian's openssl package), the
// documents are S/MIME signed with it (`openssl smime -sign`), as DDS Security requires.
#pragma once

#include <string>
#include <vector>

namespace swarmplan::dds {

struct CredentialOptions {
  int valid_days = 3650;  ///< certificates and permissions
  int min_domain = 0;     ///< domains the permissions and the governance cover
  int max_domain = 230;
  std::string openssl = "openssl";  ///< the command (PATH lookup) or a path to it
};

/// The governance document: authentication required (allow_unauthenticated_participants false,
/// enable_join_access_control true), discovery and liveliness encrypted, and for the swarm's
/// topics (rt/swarmplan/*) read and write access control with encrypted data and metadata.
[[nodiscard]] std::string governanceXml(const CredentialOptions& o);

/// The permissions of identity `name` (subject "CN=<name>,O=swarmplan"): publish on the swarm's
/// topics in partition `name` only, subscribe in partitions drone_*; everything else denied.
/// Validity [not_before, not_after] as "YYYY-MM-DDTHH:MM:SS" (UTC).
[[nodiscard]] std::string permissionsXml(const std::string& name, const std::string& not_before,
                                         const std::string& not_after, const CredentialOptions& o);

/// The certificate subject of identity `name` in openssl's -subj form ("/O=swarmplan/CN=name").
[[nodiscard]] std::string subjectOf(const std::string& name);

/// Writes the whole directory (made if missing; existing files are replaced): the CA, governance
/// and, for every name, its key, certificate and permissions. Throws std::runtime_error with
/// openssl's output when a command fails (UsageError when openssl is not installed).
void writeSwarmCredentials(const std::string& dir, const std::vector<std::string>& names,
                           const CredentialOptions& o = {});

}  // namespace swarmplan::dds
