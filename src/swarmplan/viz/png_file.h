// PNG pictures through common/atomic_file.h: Cairo encodes into the temporary file, every chunk
// it writes is checked, and the picture appears at its path only when complete.
#pragma once

#include <cairo.h>

#include <string>

namespace swarmplan::viz {

/// Writes the surface as PNG to `path` atomically. Throws IoError naming the path and the reason
/// (the write's errno text or Cairo's status).
void writePng(cairo_surface_t* surface, const std::string& path);

}  // namespace swarmplan::viz
