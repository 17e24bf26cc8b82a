#include "swarmplan/dds/security_credentials.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <openssl/bn.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <stdexcept>
#include <string_view>

#include "swarmplan/common/atomic_file.h"
#include "swarmplan/common/check.h"
#include "swarmplan/dds/openssl_util.h"
#include "swarmplan/dds/security.h"

namespace swarmplan::dds {
namespace {

namespace fs = std::filesystem;

constexpr const char* kOrganization = "swarmplan";
constexpr const char* kCaName = "swarmplan swarm CA";
/// Certificates start an hour before they are made: a drone whose clock is a little behind the
/// machine that made them still accepts them.
constexpr long kBackdateS = 3600;

[[noreturn]] void fail(const std::string& what) {
  const std::string why = ossl::errors();
  throw std::runtime_error(fmt::format("security credentials: {} failed{}", what,
                                       why.empty() ? "" : " (OpenSSL: " + why + ")"));
}

/// `bytes` into `path` through a temporary beside it created with `mode` (a key is never
/// readable by others, not even for an instant), then renamed over it. No fsync: the
/// credentials are remade when lost.
void writeFile(const fs::path& path, std::string_view bytes, mode_t mode) {
  const std::string tmp = temporaryPathBeside(path.string());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, mode);
  if (fd < 0) {
    throw IoError(fmt::format("cannot write {}: {}", path.string(), std::strerror(errno)));
  }
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      throw IoError(fmt::format("cannot write {}: {}", path.string(), std::strerror(err)));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw IoError(fmt::format("cannot write {}: {}", path.string(), std::strerror(err)));
  }
  renameOver(tmp, path.string());
}

void writeText(const fs::path& p, const std::string& text) { writeFile(p, text, 0644); }

/// "YYYY-MM-DDT00:00:00" of now + days (UTC).
std::string isoDay(int days_from_now) {
  const std::time_t t = std::time(nullptr) + static_cast<std::time_t>(days_from_now) * 86400;
  std::tm tm{};
  gmtime_r(&t, &tm);
  return fmt::format("{:04}-{:02}-{:02}T00:00:00", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday);
}

std::string domainsXml(const CredentialOptions& o, const char* indent) {
  return fmt::format("{0}<domains><id_range><min>{1}</min><max>{2}</max></id_range></domains>\n",
                     indent, o.min_domain, o.max_domain);
}

/// A fresh EC P-256 key (the one key type of the swarm: fast to make and to use, and what the
/// builtin authentication plugin takes besides RSA-2048).
ossl::PKey newKey() {
  ossl::PKey k(EVP_EC_gen("P-256"));
  if (!k) fail("EC P-256 key generation");
  return k;
}

std::string keyPem(EVP_PKEY* key) {  // PKCS#8, unencrypted, as `openssl genpkey` writes it
  ossl::Bio b(BIO_new(BIO_s_mem()));
  if (!b || PEM_write_bio_PrivateKey(b.get(), key, nullptr, nullptr, 0, nullptr, nullptr) != 1) {
    fail("writing a private key");
  }
  return ossl::memText(b.get());
}

std::string certPem(X509* cert) {
  ossl::Bio b(BIO_new(BIO_s_mem()));
  if (!b || PEM_write_bio_X509(b.get(), cert) != 1) fail("writing a certificate");
  return ossl::memText(b.get());
}

void addExtension(X509* cert, X509V3_CTX* ctx, int nid, const char* value) {
  X509_EXTENSION* ext = X509V3_EXT_conf_nid(nullptr, ctx, nid, value);
  if (ext == nullptr) fail(fmt::format("certificate extension {}", value));
  const int ok = X509_add_ext(cert, ext, -1);
  X509_EXTENSION_free(ext);
  if (ok != 1) fail(fmt::format("certificate extension {}", value));
}

/// An X.509 v3 certificate for subject O=swarmplan, CN=`cn` with `key`'s public key, valid from
/// an hour ago for `days`, a random 127-bit serial, signed ECDSA-SHA256 by `issuer_key`:
/// self-signed when `issuer` is null (the CA: CA:TRUE, may sign certificates), else an end
/// entity of `issuer` (CA:FALSE, digital signatures only).
ossl::Cert makeCertificate(const std::string& cn, EVP_PKEY* key, X509* issuer, EVP_PKEY* issuer_key,
                           int days) {
  ossl::Cert x(X509_new());
  if (!x || X509_set_version(x.get(), 2) != 1) fail("X509_new");
  BIGNUM* serial = BN_new();
  const bool serial_ok = serial != nullptr &&
                         BN_rand(serial, 127, BN_RAND_TOP_ANY, BN_RAND_BOTTOM_ANY) == 1 &&
                         BN_to_ASN1_INTEGER(serial, X509_get_serialNumber(x.get())) != nullptr;
  BN_free(serial);
  if (!serial_ok) fail("a random serial number");
  if (X509_gmtime_adj(X509_getm_notBefore(x.get()), -kBackdateS) == nullptr ||
      X509_time_adj_ex(X509_getm_notAfter(x.get()), days, 0, nullptr) == nullptr) {
    fail("certificate validity");
  }
  X509_NAME* name = X509_get_subject_name(x.get());
  const auto* org = reinterpret_cast<const unsigned char*>(kOrganization);
  const auto* common = reinterpret_cast<const unsigned char*>(cn.c_str());
  if (X509_NAME_add_entry_by_txt(name, "O", MBSTRING_UTF8, org, -1, -1, 0) != 1 ||
      X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_UTF8, common, -1, -1, 0) != 1) {
    fail("certificate subject");
  }
  if (X509_set_issuer_name(x.get(), issuer ? X509_get_subject_name(issuer) : name) != 1 ||
      X509_set_pubkey(x.get(), key) != 1) {
    fail("certificate issuer and key");
  }
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer ? issuer : x.get(), x.get(), nullptr, nullptr, 0);
  if (issuer == nullptr) {
    addExtension(x.get(), &ctx, NID_basic_constraints, "critical,CA:TRUE");
    addExtension(x.get(), &ctx, NID_key_usage, "critical,digitalSignature,keyCertSign,cRLSign");
  } else {
    addExtension(x.get(), &ctx, NID_basic_constraints, "critical,CA:FALSE");
    addExtension(x.get(), &ctx, NID_key_usage, "critical,digitalSignature");
  }
  addExtension(x.get(), &ctx, NID_subject_key_identifier, "hash");
  addExtension(x.get(), &ctx, NID_authority_key_identifier, "keyid:always");
  if (X509_sign(x.get(), issuer_key, EVP_sha256()) <= 0) fail(fmt::format("signing {}", cn));
  return x;
}

/// `text` S/MIME signed by the CA: detached, as text/plain, the CA's certificate included
/// (what `openssl smime -sign -text -signer ca.pem -inkey ca_key.pem` writes).
std::string smimeSign(const std::string& text, X509* ca, EVP_PKEY* ca_key) {
  const int flags = PKCS7_DETACHED | PKCS7_TEXT | PKCS7_STREAM;
  ossl::Bio in = ossl::memIn(text);
  ossl::Pkcs7 p7(PKCS7_sign(ca, ca_key, nullptr, in.get(), flags));
  ossl::Bio out(BIO_new(BIO_s_mem()));
  if (!p7 || !out || SMIME_write_PKCS7(out.get(), p7.get(), in.get(), flags) != 1) {
    fail("S/MIME signing");
  }
  return ossl::memText(out.get());
}

/// The swarm CA, in memory.
struct Ca {
  ossl::PKey key;
  ossl::Cert cert;
};

void makeIdentity(const CredentialOptions& o, const fs::path& dir, const Ca& ca,
                  const std::string& name) {
  const fs::path d = dir / name;
  fs::create_directories(d);
  const ossl::PKey key = newKey();
  const ossl::Cert cert =
      makeCertificate(name, key.get(), ca.cert.get(), ca.key.get(), o.valid_days);
  writeFile(d / "key.pem", keyPem(key.get()), 0600);
  writeText(d / "cert.pem", certPem(cert.get()));
  const std::string perms = permissionsXml(name, isoDay(-1), isoDay(o.valid_days), o);
  writeText(d / "permissions.xml", perms);
  writeText(d / "permissions.p7s", smimeSign(perms, ca.cert.get(), ca.key.get()));
}

}  // namespace

std::string subjectOf(const std::string& name) {
  return fmt::format("/O={}/CN={}", kOrganization, name);
}

std::string governanceXml(const CredentialOptions& o) {
  std::string x =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
      "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
      "omg_shared_ca_governance.xsd\">\n"
      "  <domain_access_rules>\n"
      "    <domain_rule>\n";
  x += domainsXml(o, "      ");
  x += "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
       "      <enable_join_access_control>true</enable_join_access_control>\n"
       "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
       "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
       "      <rtps_protection_kind>NONE</rtps_protection_kind>\n"
       "      <topic_access_rules>\n"
       "        <topic_rule>\n"
       "          <topic_expression>rt/swarmplan/*</topic_expression>\n"
       "          <enable_discovery_protection>true</enable_discovery_protection>\n"
       "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
       "          <enable_read_access_control>true</enable_read_access_control>\n"
       "          <enable_write_access_control>true</enable_write_access_control>\n"
       "          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>\n"
       "          <data_protection_kind>ENCRYPT</data_protection_kind>\n"
       "        </topic_rule>\n"
       "      </topic_access_rules>\n"
       "    </domain_rule>\n"
       "  </domain_access_rules>\n"
       "</dds>\n";
  return x;
}

std::string permissionsXml(const std::string& name, const std::string& not_before,
                           const std::string& not_after, const CredentialOptions& o) {
  std::string x =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
      "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
      "omg_shared_ca_permissions.xsd\">\n"
      "  <permissions>\n";
  x += fmt::format("    <grant name=\"{0}\">\n      <subject_name>CN={0},O={1}</subject_name>\n",
                   name, kOrganization);
  x += fmt::format(
      "      <validity><not_before>{}</not_before><not_after>{}</not_after></validity>\n",
      not_before, not_after);
  x += "      <allow_rule>\n";
  x += domainsXml(o, "        ");
  x += fmt::format(
      "        <publish>\n"
      "          <topics><topic>rt/swarmplan/*</topic></topics>\n"
      "          <partitions><partition>{}</partition></partitions>\n"
      "        </publish>\n"
      "        <subscribe>\n"
      "          <topics><topic>rt/swarmplan/*</topic></topics>\n"
      "          <partitions><partition>{}</partition></partitions>\n"
      "        </subscribe>\n",
      name, kDronePartitionPattern);
  x += "      </allow_rule>\n"
       "      <default>DENY</default>\n"
       "    </grant>\n"
       "  </permissions>\n"
       "</dds>\n";
  return x;
}

void writeSwarmCredentials(const std::string& dir, const std::vector<std::string>& names,
                           const CredentialOptions& o) {
  SP_CHECK(o.valid_days >= 1, "valid_days must be >= 1, got {}", o.valid_days);
  SP_CHECK(o.min_domain >= 0 && o.min_domain <= o.max_domain && o.max_domain <= 230,
           "domain range [{}, {}] not within [0, 230]", o.min_domain, o.max_domain);
  for (const std::string& name : names) {
    SP_CHECK(!name.empty() && name.find_first_of("/\\") == std::string::npos && name != "." &&
                 name != "..",
             "identity name '{}' is not a directory name", name);
  }
  const fs::path d = fs::absolute(dir);
  fs::create_directories(d);
  Ca ca;
  ca.key = newKey();
  ca.cert = makeCertificate(kCaName, ca.key.get(), nullptr, ca.key.get(), o.valid_days);
  if (o.keep_ca_key) {
    writeFile(d / "ca_key.pem", keyPem(ca.key.get()), 0600);
  } else {
    fs::remove(d / "ca_key.pem");  // an earlier CA's: it signs nothing of this one
  }
  writeText(d / "ca.pem", certPem(ca.cert.get()));
  const std::string gov = governanceXml(o);
  writeText(d / "governance.xml", gov);
  writeText(d / "governance.p7s", smimeSign(gov, ca.cert.get(), ca.key.get()));
  for (const std::string& name : names) makeIdentity(o, d, ca, name);
}

}  // namespace swarmplan::dds
