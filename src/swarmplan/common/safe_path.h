// Names that become paths. A scenario or suite name is free text in a YAML file; wherever one
// turns into a file or directory name (bench run directories, plots, scenario copies, the default
// bench output directory) it goes through safePathComponent first, so no name can climb out of
// the output directory (`..`, `/`) or smuggle control characters into a path.
#pragma once

#include <string>
#include <string_view>

namespace swarmplan {

/// True when `s` is well-formed UTF-8 (no overlong forms, no surrogates, at most U+10FFFF).
[[nodiscard]] bool isValidUtf8(std::string_view s);

/// `name` as a single, harmless path component: '/', '\', control characters (U+0000-U+001F,
/// U+007F) and bytes that are not valid UTF-8 become '_', a leading '.' becomes '_' (so neither
/// "." nor ".." nor a hidden name can result), an empty name becomes "_", and the result is cut
/// to at most 200 bytes (on a character boundary). Names that are already safe are unchanged.
[[nodiscard]] std::string safePathComponent(std::string_view name);

}  // namespace swarmplan
