#include "dds_config.h"

#include <cstdlib>
#include <filesystem>

#include "swarmplan/common/check.h"
#include "swarmplan/runtime/child_process.h"

namespace swarmplan::apps {

namespace fs = std::filesystem;

std::string resolveDdsConfig(const std::string& value) {
  if (!value.empty()) {
    if (value.rfind("file://", 0) == 0 || value.front() == '<') return value;
    if (!fs::is_regular_file(value)) {
      throw UsageError("--dds-config " + value +
                       ": no such file (give a Cyclone XML file, file://URI or an XML fragment)");
    }
    return "file://" + fs::absolute(value).lexically_normal().string();
  }
  if (const char* env = std::getenv("CYCLONEDDS_URI"); env != nullptr && *env != '\0') return "";
  const fs::path rel = "configs/dds/loopback.xml";
  std::vector<fs::path> candidates = {fs::current_path() / rel};
  try {
    const fs::path exe = runtime::selfExecutable();
    candidates.push_back(exe.parent_path() / ".." / rel);
    candidates.push_back(exe.parent_path() / rel);
  } catch (const fs::filesystem_error&) {
  }
  for (const auto& c : candidates) {
    if (fs::is_regular_file(c)) return "file://" + fs::absolute(c).lexically_normal().string();
  }
  throw UsageError(
      "no DDS configuration: configs/dds/loopback.xml not found from the working directory or "
      "the executable; pass --dds-config FILE or set CYCLONEDDS_URI");
}

}  // namespace swarmplan::apps
