#include "swarmplan/config/input_limits.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "swarmplan/config/config_error.h"

namespace swarmplan::config {

InputLimits& inputLimits() {
  static InputLimits limits;
  return limits;
}

std::string readInputFile(const std::string& path, const std::string& what) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (fs::is_directory(st)) {
    throw ConfigError(
        fmt::format("{}: is a directory (expected a {} YAML file)", path, what));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in || !fs::exists(st)) {
    throw ConfigError(fmt::format("{}: cannot open the {} file", path, what));
  }
  const std::uint64_t cap = inputLimits().max_bytes;
  const std::uintmax_t size = fs::is_regular_file(st) ? fs::file_size(path, ec) : 0;
  if (!ec && size > cap) {
    throw ConfigError(fmt::format(
        "{}: {} bytes is over the input size cap of {} bytes (allowed: at most {} MiB; raise it "
        "with --max-input-mb)",
        path, size, cap, cap >> 20));
  }
  // Read at most cap + 1 bytes: a FIFO or a file that grows cannot get past the cap either.
  std::string text;
  text.resize(static_cast<std::size_t>(std::min<std::uint64_t>(cap, 1 << 16)));
  std::size_t used = 0;
  while (in) {
    if (used == text.size()) {
      if (text.size() > cap) break;
      text.resize(static_cast<std::size_t>(std::min<std::uint64_t>(cap + 1, 2 * text.size() + 1)));
    }
    in.read(text.data() + used, static_cast<std::streamsize>(text.size() - used));
    used += static_cast<std::size_t>(in.gcount());
  }
  if (used > cap) {
    throw ConfigError(fmt::format(
        "{}: more than {} bytes: over the input size cap (allowed: at most {} MiB; raise it with "
        "--max-input-mb)",
        path, cap, cap >> 20));
  }
  text.resize(used);
  return text;
}

void failOutOfMemory(const std::string& path, const std::string& what) {
  throw ConfigError(fmt::format(
      "{}: out of memory while reading the {} file (allowed: inputs that fit in memory; the input "
      "size cap is {} MiB, --max-input-mb)",
      path, what, inputLimits().max_bytes >> 20));
}

}  // namespace swarmplan::config
