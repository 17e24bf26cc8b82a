#include "output_dir.h"

#include <fmt/format.h>

#include <chrono>
#include <ctime>
#include <filesystem>

#include "swarmplan/common/atomic_file.h"
#include "swarmplan/common/version.h"

namespace swarmplan::apps {

void makeOutputDir(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    throw std::runtime_error(
        fmt::format("cannot create output directory {}: {}", dir, ec.message()));
}

void writeJson(const std::string& dir, const std::string& name, const nlohmann::json& j) {
  writeFileAtomically((std::filesystem::path(dir) / name).string(), j.dump(2) + "\n");
}

nlohmann::json runInfo(const std::string& command, const std::string& scenario_file) {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return {{"command", command},
          {"scenario_file", scenario_file},
          {"git_commit", gitCommit()},
          {"created_utc", buf}};
}

}  // namespace swarmplan::apps
