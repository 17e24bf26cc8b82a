#include "output_dir.h"

#include <fmt/format.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>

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
  const std::string path = (std::filesystem::path(dir) / name).string();
  std::ofstream out(path);
  out << j.dump(2) << '\n';
  if (!out) throw std::runtime_error(fmt::format("cannot write {}", path));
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
