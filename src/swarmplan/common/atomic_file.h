// Every output file of swarmplan is written through AtomicFile: the bytes go to a hidden temporary
// file beside the target, every write and the final flush/close are checked, and commit() renames
// the temporary file over the target. So a result file is either complete or absent: a failed
// write (disk full, quota, I/O error) is reported at once with the path and the errno text, and
// no 0-byte or truncated file is left that looks like a result. See README "Bad input and
// outputs".
#pragma once

#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace swarmplan {

/// Writing an output file failed. The message names the path and the system's reason.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class AtomicFile {
 public:
  /// Opens a temporary file ".NAME.tmp.PID.N" in the target's directory (which must exist).
  /// A target that exists and is not a regular file (/dev/stdout, /dev/full, a FIFO) is written
  /// in place: there is nothing to rename over. Throws IoError.
  explicit AtomicFile(std::string path);
  /// Without commit(): closes and removes the temporary file (the target is untouched).
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// Buffered stream into the file. A failed write sets its badbit; check() turns that into an
  /// IoError with the path and errno text (streaming writers call it after every record).
  [[nodiscard]] std::ostream& stream();
  /// Writes the bytes (through the stream's buffer); throws IoError when a write failed.
  void write(std::string_view bytes);
  /// Throws IoError if any write so far failed.
  void check() const;
  /// Flushes, syncs and closes the file, then renames it over the target. Throws IoError (and
  /// removes the temporary file) on any failure. Once only.
  void commit();

  [[nodiscard]] const std::string& path() const { return path_; }
  /// Where the bytes go until commit() (== path() when written in place).
  [[nodiscard]] const std::string& tempPath() const { return temp_; }

 private:
  class Buffer;
  [[noreturn]] void fail(const std::string& what, int err);
  void discard() noexcept;

  std::string path_;
  std::string temp_;
  bool in_place_ = false;
  bool done_ = false;
  int fd_ = -1;
  std::unique_ptr<Buffer> buf_;
  std::unique_ptr<std::ostream> stream_;
};

/// The whole file at once: AtomicFile(path), write(bytes), commit().
void writeFileAtomically(const std::string& path, std::string_view bytes);

/// A fresh temporary path beside `target` (".NAME.tmp.PID.N" in its directory) for a file that
/// another program writes; renameOver() then moves it into place.
[[nodiscard]] std::string temporaryPathBeside(const std::string& target);
/// Renames `from` over `to`; throws IoError naming both and the errno text.
void renameOver(const std::string& from, const std::string& to);

}  // namespace swarmplan
