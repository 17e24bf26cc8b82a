#include "px4_sitl.h"

#include <fmt/format.h>
#include <signal.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include "swarmplan/common/check.h"

namespace swarmplan::apps {
namespace {

namespace fs = std::filesystem;

bool isKit(const fs::path& d) {
  return fs::exists(d / "bin/px4") && fs::exists(d / "bin/MicroXRCEAgent") &&
         fs::exists(d / "etc/init.d-posix/rcS");
}

std::vector<std::string> candidates(const std::string& flag) {
  if (!flag.empty()) return {flag};
  if (const char* env = std::getenv("SWARMPLAN_PX4_KIT"); env != nullptr && *env != '\0') {
    return {env};
  }
  return {"../shared/px4-sitl", std::string(SWARMPLAN_SOURCE_TREE) + "/../shared/px4-sitl"};
}

/// A link (or a file holding only a link's target, as a copy that lost its links leaves it):
/// the file it names in `dir`, else itself.
fs::path linkTarget(const fs::path& file) {
  if (fs::is_symlink(file)) return fs::canonical(file);
  if (fs::file_size(file) < 256) {
    std::ifstream in(file);
    std::string name;
    std::getline(in, name);
    if (!name.empty() && name.find('/') == std::string::npos &&
        fs::exists(file.parent_path() / name)) {
      return fs::canonical(file.parent_path() / name);
    }
  }
  return fs::canonical(file);
}

/// DIR/px4/kit: bin/ and lib/ of links to the kit's files (PX4 runs its start-up script with
/// px4-<module> links next to its binary; the agent needs its library's soname) and etc/.
fs::path linkKit(const fs::path& kit, const fs::path& dir) {
  fs::remove_all(dir);
  for (const char* sub : {"bin", "lib"}) {
    fs::create_directories(dir / sub);
    for (const auto& e : fs::directory_iterator(kit / sub)) {
      fs::create_symlink(linkTarget(e.path()), dir / sub / e.path().filename());
    }
  }
  fs::create_directory_symlink(fs::canonical(kit / "etc"), dir / "etc");
  return dir;
}

}  // namespace

std::optional<std::string> px4KitIfPresent(const std::string& flag) {
  for (const auto& c : candidates(flag)) {
    if (isKit(c)) return fs::canonical(c).string();
  }
  return std::nullopt;
}

std::string findPx4Kit(const std::string& flag) {
  if (auto k = px4KitIfPresent(flag)) return *k;
  std::string looked;
  for (const auto& c : candidates(flag)) looked += (looked.empty() ? "" : ", ") + c;
  throw UsageError(fmt::format(
      "no PX4 SITL kit (bin/px4, bin/MicroXRCEAgent, etc/) in {}. Point --px4-kit or "
      "SWARMPLAN_PX4_KIT at one, or build it: PX4-Autopilot (git clone --recursive "
      "https://github.com/PX4/PX4-Autopilot; make px4_sitl sihsim_quadx, or make "
      "px4_sitl_default) and Micro-XRCE-DDS-Agent v2.4.2 (cmake against Fast DDS 2.9), laid out "
      "as bin/px4, bin/MicroXRCEAgent, lib/, etc/ (docs/px4.md, 'Getting PX4 SITL')",
      looked));
}

void stopProcesses(std::vector<runtime::ChildProcess>& children, double grace_s) {
  for (auto& c : children) c.signal(SIGTERM);
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s);
  for (;;) {
    bool running = false;
    for (auto& c : children) running = !c.poll() || running;
    if (!running) return;
    if (std::chrono::steady_clock::now() > until) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (auto& c : children) c.signal(SIGKILL);
  for (auto& c : children) {
    while (!c.poll()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

std::vector<double> px4LandStarts(const std::vector<AgentProcessReport>& reports) {
  std::vector<double> t;
  for (const auto& r : reports) {
    const auto& c = r.counters;
    t.push_back(c.is_object() && c.contains("land_start_s") && c["land_start_s"].is_number()
                    ? c["land_start_s"].get<double>()
                    : -1.0);
  }
  return t;
}

std::vector<runtime::ChildProcess> startPx4Sitl(const Px4SitlOptions& o) {
  for (const auto& p : o.params) {
    const auto eq = p.find('=');
    if (eq == 0 || eq == std::string::npos || eq + 1 == p.size() ||
        p.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_") < eq) {
      throw UsageError(fmt::format("--px4-param {}: not NAME=VALUE (a PX4 parameter name)", p));
    }
  }
  const fs::path base = fs::absolute(fs::path(o.run_dir) / "px4");
  fs::create_directories(base);
  const fs::path kit = linkKit(o.kit, base / "kit");
  std::vector<runtime::ChildProcess> children;
  std::vector<std::string> env = {
      "PX4_SIM_MODEL=sihsim_quadx", "PX4_SIMULATOR=sihsim", "PX4_PARAM_UXRCE_DDS_PTCFG=1",
      fmt::format("ROS_DOMAIN_ID={}", o.domain),  // rcS sets UXRCE_DDS_DOM_ID from it
      "PX4_PARAM_COM_OBL_RC_ACT=5"};  // offboard lost: hold (docs/px4.md, "A dead agent")
  for (const auto& p : o.params) env.push_back("PX4_PARAM_" + p);
  for (int i = 0; i < o.drones; ++i) {
    const fs::path work = base / fmt::format("px4_{}", i);
    fs::remove_all(work);  // a clean start: no parameters.bson, dataman of an earlier run
    fs::create_directories(work);
    // One agent per instance (one serving six stopped answering their pings here).
    const int port = o.udp_port + i;
    children.emplace_back((kit / "bin/MicroXRCEAgent").string(),
                          std::vector<std::string>{"udp4", "-p", std::to_string(port)},
                          (work / "xrce_agent.log").string(), SIGTERM, work.string(),
                          std::vector<std::string>{"LD_LIBRARY_PATH=" + (kit / "lib").string()});
    std::vector<std::string> px4_env = env;
    px4_env.push_back(fmt::format("PX4_UXRCE_DDS_PORT={}", port));
    children.emplace_back(
        (kit / "bin/px4").string(),
        std::vector<std::string>{"-d", "-i", std::to_string(i), (kit / "etc").string()},
        (work / "px4.log").string(), SIGTERM, work.string(), px4_env);
  }
  return children;
}

}  // namespace swarmplan::apps
