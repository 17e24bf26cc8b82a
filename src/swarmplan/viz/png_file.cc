#include "swarmplan/viz/png_file.h"

#include <fmt/format.h>

#include "swarmplan/common/atomic_file.h"

namespace swarmplan::viz {
namespace {

struct PngSink {
  AtomicFile* file;
  std::string error;  ///< the first write error
};

cairo_status_t writeChunk(void* closure, const unsigned char* data, unsigned int length) {
  auto* sink = static_cast<PngSink*>(closure);
  try {
    sink->file->write({reinterpret_cast<const char*>(data), length});
  } catch (const IoError& e) {
    sink->error = e.what();
    return CAIRO_STATUS_WRITE_ERROR;
  }
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

void writePng(cairo_surface_t* surface, const std::string& path) {
  cairo_surface_flush(surface);
  AtomicFile file(path);
  PngSink sink{&file, {}};
  const cairo_status_t st = cairo_surface_write_to_png_stream(surface, writeChunk, &sink);
  if (!sink.error.empty()) throw IoError(sink.error);
  if (st != CAIRO_STATUS_SUCCESS) {
    throw IoError(fmt::format("cannot write {}: {}", path, cairo_status_to_string(st)));
  }
  file.commit();
}

}  // namespace swarmplan::viz
