#include "swarmplan/dds/security.h"

#include <dlfcn.h>

#include <charconv>
#include <cstdlib>
#include <filesystem>

#include "swarmplan/common/check.h"

namespace swarmplan::dds {
namespace {

namespace fs = std::filesystem;

constexpr const char* kPluginFile = "libdds_security_auth.so";

std::string fileUri(const std::string& path) {
  return "file:" + fs::absolute(path).lexically_normal().string();
}

/// The directory of the shared object that holds dds_create_participant (libddsc).
std::string ddscDir() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&dds_create_participant), &info) == 0 ||
      info.dli_fname == nullptr) {
    return {};
  }
  std::error_code ec;
  const fs::path lib = fs::canonical(info.dli_fname, ec);
  return ec ? std::string() : lib.parent_path().string();
}

/// "DIR/libdds_security_NAME.so", or the bare name for Cyclone's own search when dir is empty.
std::string pluginPath(const std::string& dir, const char* name) {
  const std::string file = std::string("libdds_security_") + name + ".so";
  return dir.empty() ? std::string("dds_security_") + name : dir + "/" + file;
}

}  // namespace

std::string droneIdentity(int id) { return kDronePartitionPrefix + std::to_string(id); }

std::optional<int> droneIdFromPartition(std::string_view name) {
  const std::string_view prefix = kDronePartitionPrefix;
  if (name.size() <= prefix.size() || name.substr(0, prefix.size()) != prefix) return std::nullopt;
  const std::string_view digits = name.substr(prefix.size());
  if (digits.size() > 9 || (digits.size() > 1 && digits.front() == '0') ||
      digits.find_first_not_of("0123456789") != std::string_view::npos) {
    return std::nullopt;
  }
  int id = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), id);
  if (ec != std::errc() || end != digits.data() + digits.size()) return std::nullopt;
  return id;
}

SecurityFiles securityFiles(const std::string& dir, const std::string& identity) {
  const fs::path d(dir);
  SecurityFiles f;
  f.ca = (d / "ca.pem").string();
  f.governance = (d / "governance.p7s").string();
  f.certificate = (d / identity / "cert.pem").string();
  f.private_key = (d / identity / "key.pem").string();
  f.permissions = (d / identity / "permissions.p7s").string();
  return f;
}

std::string securityPluginDir() {
  if (const char* env = std::getenv("SWARMPLAN_DDS_SECURITY_LIB_DIR"); env && *env) return env;
  const std::string dir = ddscDir();
  if (dir.empty()) return {};
  for (const std::string& candidate : {dir, dir + "/libddsc0debian"}) {
    if (fs::is_regular_file(candidate + "/" + kPluginFile)) return candidate;
  }
  return {};
}

std::vector<std::pair<std::string, std::string>> securityProperties(const std::string& dir,
                                                                    const std::string& identity) {
  const SecurityFiles f = securityFiles(dir, identity);
  for (const std::string& p : {f.ca, f.governance, f.certificate, f.private_key, f.permissions}) {
    if (!fs::is_regular_file(p)) {
      throw UsageError("--security " + dir + ": missing " + p +
                       " (make the credentials with `swarmplan security init " + dir +
                       " --scenario FILE`)");
    }
  }
  const std::string lib = securityPluginDir();
  return {
      {"dds.sec.auth.library.path", pluginPath(lib, "auth")},
      {"dds.sec.auth.library.init", "init_authentication"},
      {"dds.sec.auth.library.finalize", "finalize_authentication"},
      {"dds.sec.crypto.library.path", pluginPath(lib, "crypto")},
      {"dds.sec.crypto.library.init", "init_crypto"},
      {"dds.sec.crypto.library.finalize", "finalize_crypto"},
      {"dds.sec.access.library.path", pluginPath(lib, "ac")},
      {"dds.sec.access.library.init", "init_access_control"},
      {"dds.sec.access.library.finalize", "finalize_access_control"},
      {"dds.sec.auth.identity_ca", fileUri(f.ca)},
      {"dds.sec.auth.identity_certificate", fileUri(f.certificate)},
      {"dds.sec.auth.private_key", fileUri(f.private_key)},
      {"dds.sec.access.permissions_ca", fileUri(f.ca)},
      {"dds.sec.access.governance", fileUri(f.governance)},
      {"dds.sec.access.permissions", fileUri(f.permissions)},
  };
}

std::optional<int> SenderIdentity::droneId(dds_entity_t reader, dds_instance_handle_t publication) {
  if (const auto it = cache_.find(publication); it != cache_.end()) return it->second;
  dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, publication);
  if (ep == nullptr) return std::nullopt;  // not (yet, or no longer) matched: not cached
  std::optional<int> id;
  uint32_t n = 0;
  char** names = nullptr;
  if (ep->qos != nullptr && dds_qget_partition(ep->qos, &n, &names)) {
    if (n == 1) id = droneIdFromPartition(names[0]);
    for (uint32_t i = 0; i < n; ++i) dds_free(names[i]);
    dds_free(names);
  }
  dds_builtintopic_free_endpoint(ep);
  cache_.emplace(publication, id);
  return id;
}

}  // namespace swarmplan::dds
