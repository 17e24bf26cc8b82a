// Bounds on what the loaders read (scenario and suite files), checked before and while parsing, so
// that no input can make a loader take unbounded memory or time: the file's size (checked before
// it is read), the number of YAML nodes and the nesting depth (counted by a first, event-only
// pass that allocates no nodes), and an allocation failure while reading, which is reported as
// the input's fault (ConfigError, exit 2) like every other bad input.
#pragma once

#include <cstdint>
#include <string>

namespace swarmplan::config {

/// One YAML node may come per this many bytes of the size cap (the node cap follows the size
/// cap): yaml-cpp takes ~470 bytes of memory per node (a 990 000-node list: 471 MB, 3.1 s).
inline constexpr std::uint64_t kBytesPerNodeAllowed = 40;

struct InputLimits {
  std::uint64_t max_bytes = 8ULL << 20;  ///< file size (8 MiB; scale_1000.yaml has 57 kB)
  /// YAML nodes (scalars, lists, mappings, aliases): 209 715 at 8 MiB (~100 MB of nodes);
  /// scale_1000.yaml has about 11 000.
  std::uint64_t max_nodes = max_bytes / kBytesPerNodeAllowed;
  int max_depth = 64;  ///< nesting levels of lists and mappings

  /// The limits for a size cap of `bytes` (the node cap scaled with it).
  [[nodiscard]] static InputLimits forMaxBytes(std::uint64_t bytes) {
    InputLimits l;
    l.max_bytes = bytes;
    l.max_nodes = bytes / kBytesPerNodeAllowed;
    return l;
  }
};

/// The process-wide limits every loader applies; the CLI sets them from --max-input-mb once at
/// start (InputLimits::forMaxBytes, before any loader runs, on one thread).
[[nodiscard]] InputLimits& inputLimits();

/// The text of the input file `path` (`what`: "scenario", "suite"). Throws ConfigError for a
/// directory, a file that cannot be opened, or one over inputLimits().max_bytes (checked on the
/// file's size before any of it is read).
[[nodiscard]] std::string readInputFile(const std::string& path, const std::string& what);

/// "FILE: out of memory reading the WHAT file (...)": what a loader throws for std::bad_alloc.
[[noreturn]] void failOutOfMemory(const std::string& path, const std::string& what);

}  // namespace swarmplan::config
