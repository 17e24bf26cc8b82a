// The swarm's DDS Security credentials (`swarmplan security init`, and the throwaway ones every
// `swarmplan launch` makes in its run directory): a CA, one certificate and key per identity,
// signed governance and signed permissions per identity (layout: security.h). Everything is made
// in this process with OpenSSL 3's libcrypto, in one pass: EC P-256 keys, certificates signed
// ECDSA-SHA256 by the CA, the documents S/MIME signed (detached, text, as `openssl smime -sign
// -text` writes them), which is what DDS Security's builtin plugins read.
#pragma once

#include <string>
#include <vector>

namespace swarmplan::dds {

struct CredentialOptions {
  int valid_days = 3650;  ///< certificates and permissions
  int min_domain = 0;     ///< domains the permissions and the governance cover
  int max_domain = 230;
  /// Write the CA's private key to DIR/ca_key.pem (mode 0600; `security init`: to sign more by
  /// hand). false: the key never leaves this process's memory and is gone when the call
  /// returns, so nobody can sign another identity for this swarm (launch's throwaway
  /// credentials); a stale DIR/ca_key.pem is removed.
  bool keep_ca_key = true;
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
/// and, for every name, its key (mode 0600 from its creation), certificate and permissions.
/// Throws std::runtime_error with OpenSSL's reason, IoError when a file cannot be written.
void writeSwarmCredentials(const std::string& dir, const std::vector<std::string>& names,
                           const CredentialOptions& o = {});

}  // namespace swarmplan::dds
