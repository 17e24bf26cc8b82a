#include "swarmplan/dds/security_check.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <optional>
#include <sstream>
#include <string_view>

#include "swarmplan/common/check.h"
#include "swarmplan/dds/openssl_util.h"
#include "swarmplan/dds/security.h"

namespace swarmplan::dds {
namespace {

namespace fs = std::filesystem;

std::optional<std::string> readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// --- The few XML elements the check reads (governance and permissions, OMG DDS Security 9.4) ---

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

/// The contents of every <tag ...>...</tag> in `xml` (not nested in itself).
std::vector<std::string_view> elements(std::string_view xml, std::string_view tag) {
  std::vector<std::string_view> out;
  std::string open = "<", close = "</";  // (appended: GCC 12 warns on "<" + std::string)
  open.append(tag);
  close.append(tag).push_back('>');
  std::size_t pos = 0;
  while ((pos = xml.find(open, pos)) != std::string_view::npos) {
    const std::size_t after = pos + open.size();
    if (after >= xml.size()) break;
    const char c = xml[after];
    if (c != '>' && c != '/' && !std::isspace(static_cast<unsigned char>(c))) {
      pos = after;  // a longer tag name (<domains> for <domain>)
      continue;
    }
    const std::size_t gt = xml.find('>', after);
    if (gt == std::string_view::npos) break;
    if (xml[gt - 1] == '/') {  // <tag/>
      out.emplace_back();
      pos = gt + 1;
      continue;
    }
    const std::size_t end = xml.find(close, gt + 1);
    if (end == std::string_view::npos) break;
    out.push_back(xml.substr(gt + 1, end - gt - 1));
    pos = end + close.size();
  }
  return out;
}

std::optional<std::string_view> firstText(std::string_view xml, std::string_view tag) {
  const auto e = elements(xml, tag);
  if (e.empty()) return std::nullopt;
  return trim(e.front());
}

std::optional<long> number(std::optional<std::string_view> s) {
  if (!s) return std::nullopt;
  long v = 0;
  const auto [end, ec] = std::from_chars(s->data(), s->data() + s->size(), v);
  if (ec != std::errc() || end != s->data() + s->size()) return std::nullopt;
  return v;
}

/// Whether a <domains> list (ids and id ranges) holds `domain`.
bool domainsHold(std::string_view domains, int domain) {
  for (const auto id : elements(domains, "id")) {
    if (number(trim(id)) == domain) return true;
  }
  for (const auto range : elements(domains, "id_range")) {
    const auto lo = number(firstText(range, "min"));
    const auto hi = number(firstText(range, "max"));
    if ((lo || hi) && domain >= lo.value_or(0) && domain <= hi.value_or(1L << 30)) return true;
  }
  return false;
}

/// "YYYY-MM-DDTHH:MM:SS" (UTC; a trailing zone is not read) as a time; nullopt when not that.
std::optional<std::time_t> isoTime(std::string_view s) {
  std::tm tm{};
  std::istringstream in{std::string(s)};
  in >> std::get_time(&tm, "%Y-%m-%dT%H:%M:%S");
  if (in.fail()) return std::nullopt;
  return timegm(&tm);
}

/// A distinguished name as its sorted "KEY=value" parts, spaces around them dropped: how the
/// access control plugin compares a grant's subject_name with the certificate's subject.
std::vector<std::string> dnParts(std::string_view dn) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= dn.size(); ++i) {
    if (i == dn.size() || dn[i] == ',' || dn[i] == '/') {
      const std::string_view p = trim(dn.substr(start, i - start));
      if (!p.empty()) {
        const std::size_t eq = p.find('=');
        std::string key(trim(p.substr(0, eq)));
        std::transform(key.begin(), key.end(), key.begin(),
                       [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
        parts.push_back(key + "=" +
                        std::string(eq == std::string_view::npos ? "" : trim(p.substr(eq + 1))));
      }
      start = i + 1;
    }
  }
  std::sort(parts.begin(), parts.end());
  return parts;
}

std::string commonName(X509* cert) {
  X509_NAME* name = X509_get_subject_name(cert);
  const int i = X509_NAME_get_index_by_NID(name, NID_commonName, -1);
  if (i < 0) return {};
  const ASN1_STRING* s = X509_NAME_ENTRY_get_data(X509_NAME_get_entry(name, i));
  return std::string(reinterpret_cast<const char*>(ASN1_STRING_get0_data(s)),
                     static_cast<std::size_t>(ASN1_STRING_length(s)));
}

// --- OpenSSL ---

ossl::Cert readCert(const std::string& pem) {
  ossl::Bio b = ossl::memIn(pem);
  ossl::Cert c(PEM_read_bio_X509(b.get(), nullptr, nullptr, nullptr));
  ERR_clear_error();
  return c;
}

/// No passphrase prompt: an encrypted key is unreadable, as it is to the plugin without one.
int noPassword(char*, int, int, void*) { return -1; }

ossl::PKey readKey(const std::string& pem) {
  ossl::Bio b = ossl::memIn(pem);
  ossl::PKey k(PEM_read_bio_PrivateKey(b.get(), nullptr, noPassword, nullptr));
  ERR_clear_error();
  return k;
}

/// A store holding the CA, checking at `now`.
ossl::Store caStore(X509* ca, std::time_t now) {
  ossl::Store store(X509_STORE_new());
  SP_CHECK(store != nullptr && X509_STORE_add_cert(store.get(), ca) == 1, "X509_STORE: {}",
           ossl::errors());
  X509_VERIFY_PARAM_set_time(X509_STORE_get0_param(store.get()), now);
  return store;
}

/// X509_V_OK or why `cert` does not verify against `store`.
int verifyCert(X509_STORE* store, X509* cert) {
  ossl::StoreCtx ctx(X509_STORE_CTX_new());
  SP_CHECK(ctx != nullptr && X509_STORE_CTX_init(ctx.get(), store, cert, nullptr) == 1,
           "X509_STORE_CTX: {}", ossl::errors());
  const int ok = X509_verify_cert(ctx.get());
  const int err = X509_STORE_CTX_get_error(ctx.get());
  ERR_clear_error();
  return ok == 1 ? X509_V_OK : (err == X509_V_OK ? X509_V_ERR_UNSPECIFIED : err);
}

/// A certificate's verification error in words.
std::string certError(int err, X509* cert, const std::string& ca_path) {
  switch (err) {
    case X509_V_ERR_CERT_HAS_EXPIRED:
      return fmt::format("expired on {}", ossl::timeText(X509_get0_notAfter(cert)));
    case X509_V_ERR_CERT_NOT_YET_VALID:
      return fmt::format("not valid before {}", ossl::timeText(X509_get0_notBefore(cert)));
    case X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT_LOCALLY:
    case X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT:
    case X509_V_ERR_UNABLE_TO_VERIFY_LEAF_SIGNATURE:
    case X509_V_ERR_CERT_SIGNATURE_FAILURE:
    case X509_V_ERR_DEPTH_ZERO_SELF_SIGNED_CERT:
    case X509_V_ERR_SELF_SIGNED_CERT_IN_CHAIN:
      return fmt::format("not signed by the swarm CA {} (issuer: {})", ca_path,
                         ossl::nameText(X509_get_issuer_name(cert)));
    default:
      return fmt::format("does not verify against {}: {}", ca_path,
                         X509_verify_cert_error_string(err));
  }
}

/// The signed text of an S/MIME document signed by the CA in `store` (as the access control
/// plugin reads governance and permissions), or why not.
struct Signed {
  std::string text;
  std::string error;
};
Signed readSigned(const std::string& smime, X509_STORE* store, const std::string& ca_path) {
  ossl::Bio in = ossl::memIn(smime);
  BIO* content = nullptr;
  ossl::Pkcs7 p7(SMIME_read_PKCS7(in.get(), &content));
  ossl::Bio content_owner(content);
  if (!p7) {
    ERR_clear_error();
    return {"", "not an S/MIME signed document"};
  }
  ossl::Bio out(BIO_new(BIO_s_mem()));
  const int ok = PKCS7_verify(p7.get(), nullptr, store, content, out.get(), PKCS7_TEXT);
  const std::string why = ossl::errors();
  if (ok != 1) {
    return {"", fmt::format("its signature does not verify against the swarm CA {} ({})", ca_path,
                            why)};
  }
  return {ossl::memText(out.get()), ""};
}

class Checker {
 public:
  Checker(std::string dir, int domain, std::time_t now)
      : dir_(std::move(dir)), domain_(domain), now_(now) {}

  void shared() {
    const SecurityFiles f = securityFiles(dir_, "x");
    ca_path_ = f.ca;
    const auto ca = readFile(f.ca);
    if (!ca) {
      return problem("", f.ca, "missing (make the credentials with `swarmplan security init`)");
    }
    ca_ = readCert(*ca);
    if (!ca_) return problem("", f.ca, "not a PEM certificate");
    if (X509_check_ca(ca_.get()) < 1) {
      problem("", f.ca, "not a CA certificate (basicConstraints CA:TRUE)");
      ca_.reset();
      return;
    }
    store_ = caStore(ca_.get(), now_);
    if (const int err = verifyCert(store_.get(), ca_.get()); err != X509_V_OK) {
      problem("", f.ca, "the swarm CA is " + certError(err, ca_.get(), f.ca));
      ca_.reset();  // nothing it signed can be checked
      return;
    }
    const auto gov = readFile(f.governance);
    if (!gov) return problem("", f.governance, "missing");
    const Signed g = readSigned(*gov, store_.get(), f.ca);
    if (!g.error.empty()) return problem("", f.governance, g.error);
    bool covered = false;
    for (const auto rule : elements(g.text, "domain_rule")) {
      for (const auto d : elements(rule, "domains")) covered = covered || domainsHold(d, domain_);
    }
    if (!covered) {
      problem("", f.governance, fmt::format("no domain rule covers DDS domain {}", domain_));
    }
  }

  void identity(const std::string& name) {
    const SecurityFiles f = securityFiles(dir_, name);
    const auto cert_pem = readFile(f.certificate);
    const auto key_pem = readFile(f.private_key);
    const auto perm = readFile(f.permissions);
    bool missing = false;
    for (const auto& [text, path] :
         {std::pair{&cert_pem, &f.certificate}, std::pair{&key_pem, &f.private_key},
          std::pair{&perm, &f.permissions}}) {
      if (!*text) {
        problem(name, *path, "missing (make the credentials with `swarmplan security init`)");
        missing = true;
      }
    }
    if (missing) return;
    const ossl::Cert cert = readCert(*cert_pem);
    if (!cert) return problem(name, f.certificate, "not a PEM certificate");
    const ossl::PKey key = readKey(*key_pem);
    if (!key) {
      return problem(name, f.private_key,
                     "not a readable private key (PEM, unencrypted: what `swarmplan security "
                     "init` writes)");
    }
    if (X509_check_private_key(cert.get(), key.get()) != 1) {
      ERR_clear_error();
      return problem(name, f.private_key, fmt::format("not the key of {}", f.certificate));
    }
    const std::string subject = ossl::nameText(X509_get_subject_name(cert.get()));
    if (commonName(cert.get()) != name) {
      return problem(name, f.certificate, fmt::format("issued to {}, not to CN={}", subject, name));
    }
    if (!ca_) return;  // the CA's problem is said once; nothing else can be checked
    if (const int err = verifyCert(store_.get(), cert.get()); err != X509_V_OK) {
      return problem(name, f.certificate, certError(err, cert.get(), ca_path_));
    }
    const Signed p = readSigned(*perm, store_.get(), ca_path_);
    if (!p.error.empty()) return problem(name, f.permissions, p.error);
    grant(name, f.permissions, p.text, subject);
  }

  [[nodiscard]] const std::vector<CredentialProblem>& problems() const { return problems_; }

 private:
  /// The permissions' grant for the certificate's subject: valid now, allowing the domain.
  void grant(const std::string& name, const std::string& path, std::string_view doc,
             const std::string& subject) {
    const std::vector<std::string> want = dnParts(subject);
    std::vector<std::string> others;
    for (const auto g : elements(doc, "grant")) {
      const std::string_view sn = firstText(g, "subject_name").value_or("");
      if (dnParts(sn) != want) {
        others.emplace_back(sn);
        continue;
      }
      const auto nb = firstText(g, "not_before");
      const auto na = firstText(g, "not_after");
      const auto from = nb ? isoTime(*nb) : std::nullopt;
      const auto to = na ? isoTime(*na) : std::nullopt;
      if (!from || !to) {
        return problem(name, path, "its grant has no readable validity (not_before, not_after)");
      }
      if (now_ < *from) return problem(name, path, fmt::format("not valid before {} UTC", *nb));
      if (now_ > *to) return problem(name, path, fmt::format("expired on {} UTC", *na));
      for (const auto rule : elements(g, "allow_rule")) {
        for (const auto d : elements(rule, "domains")) {
          if (domainsHold(d, domain_)) return;
        }
      }
      return problem(name, path, fmt::format("no allow rule for DDS domain {}", domain_));
    }
    std::string list;
    for (const auto& o : others) list += (list.empty() ? "" : "; ") + o;
    problem(name, path,
            fmt::format("no grant for the certificate's subject {} (grants: {})", subject,
                        list.empty() ? "none" : list));
  }

  void problem(const std::string& identity, const std::string& path, const std::string& what) {
    problems_.push_back({identity, fmt::format("{}: {}", path, what)});
  }

  std::string dir_;
  int domain_;
  std::time_t now_;
  std::string ca_path_;
  ossl::Cert ca_;
  ossl::Store store_;
  std::vector<CredentialProblem> problems_;
};

}  // namespace

std::vector<CredentialProblem> checkCredentials(const std::string& dir,
                                                const std::vector<std::string>& identities,
                                                int domain, std::time_t now) {
  Checker c(dir, domain, now);
  c.shared();
  for (const std::string& name : identities) c.identity(name);
  return c.problems();
}

std::string identityLabel(const std::string& identity) {
  if (identity.empty()) return "the swarm";
  if (identity == kRecorderIdentity) return "the recorder";
  if (const auto id = droneIdFromPartition(identity)) return fmt::format("drone {}", *id);
  return identity;
}

void requireValidCredentials(const std::string& dir, const std::vector<std::string>& identities,
                             int domain, const std::string& what) {
  const std::vector<CredentialProblem> problems = checkCredentials(dir, identities, domain);
  if (problems.empty()) return;
  std::string text = what;
  for (const auto& p : problems) {
    text += fmt::format("\n  {}: {}", identityLabel(p.identity), p.reason);
  }
  throw UsageError(text);
}

}  // namespace swarmplan::dds
