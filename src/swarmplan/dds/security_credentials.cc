#include "swarmplan/dds/security_credentials.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "swarmplan/common/check.h"
#include "swarmplan/dds/security.h"

extern char** environ;

namespace swarmplan::dds {
namespace {

namespace fs = std::filesystem;

constexpr const char* kOrganization = "swarmplan";

std::string readAll(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void writeText(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::trunc);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + p.string());
}

/// Runs openssl with args (no shell), its output into dir/openssl.log; throws on failure.
void runOpenssl(const CredentialOptions& o, const fs::path& dir,
                const std::vector<std::string>& args) {
  std::vector<std::string> argv_s = {o.openssl};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  const fs::path log = dir / "openssl.log";
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0600);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, o.openssl.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) {
    throw UsageError(fmt::format("cannot run '{}': {} (install Debian's openssl package)",
                                 o.openssl, std::strerror(rc)));
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::string cmd;
    for (const auto& a : argv_s) cmd += (cmd.empty() ? "" : " ") + a;
    throw std::runtime_error(fmt::format("{} failed:\n{}", cmd, readAll(log)));
  }
}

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

/// A fresh EC P-256 key: openssl 3 `genpkey`, PEM (PKCS#8), readable by the owner only.
void makeKey(const CredentialOptions& o, const fs::path& dir, const fs::path& key) {
  runOpenssl(
      o, dir,
      {"genpkey", "-algorithm", "EC", "-pkeyopt", "ec_paramgen_curve:P-256", "-out", key.string()});
  fs::permissions(key, fs::perms::owner_read | fs::perms::owner_write);
}

void makeCa(const CredentialOptions& o, const fs::path& dir) {
  makeKey(o, dir, dir / "ca_key.pem");
  runOpenssl(o, dir,
             {"req", "-new", "-x509", "-key", (dir / "ca_key.pem").string(), "-out",
              (dir / "ca.pem").string(), "-days", std::to_string(o.valid_days), "-subj",
              fmt::format("/O={}/CN=swarmplan swarm CA", kOrganization), "-addext",
              "basicConstraints=critical,CA:TRUE", "-addext",
              "keyUsage=critical,digitalSignature,keyCertSign,cRLSign"});
}

void smimeSign(const CredentialOptions& o, const fs::path& dir, const fs::path& in,
               const fs::path& out) {
  runOpenssl(o, dir,
             {"smime", "-sign", "-text", "-in", in.string(), "-out", out.string(), "-signer",
              (dir / "ca.pem").string(), "-inkey", (dir / "ca_key.pem").string()});
}

void makeIdentity(const CredentialOptions& o, const fs::path& dir, const std::string& name,
                  int serial) {
  const fs::path d = dir / name;
  fs::create_directories(d);
  makeKey(o, dir, d / "key.pem");
  runOpenssl(o, dir,
             {"req", "-new", "-key", (d / "key.pem").string(), "-out", (d / "cert.csr").string(),
              "-subj", subjectOf(name)});
  runOpenssl(o, dir,
             {"x509", "-req", "-in", (d / "cert.csr").string(), "-CA", (dir / "ca.pem").string(),
              "-CAkey", (dir / "ca_key.pem").string(), "-set_serial", std::to_string(serial),
              "-days", std::to_string(o.valid_days), "-out", (d / "cert.pem").string()});
  fs::remove(d / "cert.csr");
  writeText(d / "permissions.xml", permissionsXml(name, isoDay(-1), isoDay(o.valid_days), o));
  smimeSign(o, dir, d / "permissions.xml", d / "permissions.p7s");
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
  const fs::path d = fs::absolute(dir);
  fs::create_directories(d);
  makeCa(o, d);
  writeText(d / "governance.xml", governanceXml(o));
  smimeSign(o, d, d / "governance.xml", d / "governance.p7s");
  int serial = 2;
  for (const std::string& name : names) makeIdentity(o, d, name, serial++);
  fs::remove(d / "openssl.log");
}

}  // namespace swarmplan::dds
