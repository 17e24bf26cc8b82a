#include "swarmplan/common/atomic_file.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <streambuf>
#include <vector>

namespace swarmplan {
namespace {

namespace fs = std::filesystem;

std::atomic<unsigned> g_counter{0};

/// Writes all of [data, data + n) to fd; the errno of the failure, 0 on success.
int writeAll(int fd, const char* data, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (w == 0) return EIO;
    data += w;
    n -= static_cast<std::size_t>(w);
  }
  return 0;
}

std::string describe(int err) { return std::strerror(err); }

}  // namespace

/// A streambuf over a file descriptor that remembers the errno of the first failed write.
class AtomicFile::Buffer : public std::streambuf {
 public:
  explicit Buffer(int fd) : fd_(fd), data_(64 * 1024) {
    setp(data_.data(), data_.data() + data_.size());
  }
  [[nodiscard]] int error() const { return error_; }
  /// Writes what is buffered; false on failure (error() tells why).
  bool drain() {
    if (error_ != 0) return false;
    const std::size_t n = static_cast<std::size_t>(pptr() - pbase());
    if (n > 0) error_ = writeAll(fd_, pbase(), n);
    setp(data_.data(), data_.data() + data_.size());
    return error_ == 0;
  }

 protected:
  int_type overflow(int_type ch) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(ch, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(ch);
      pbump(1);
    }
    return traits_type::not_eof(ch);
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    if (error_ != 0) return 0;
    if (n <= epptr() - pptr()) {
      std::memcpy(pptr(), s, static_cast<std::size_t>(n));
      pbump(static_cast<int>(n));
      return n;
    }
    if (!drain()) return 0;
    if (static_cast<std::size_t>(n) >= data_.size()) {
      error_ = writeAll(fd_, s, static_cast<std::size_t>(n));
      return error_ == 0 ? n : 0;
    }
    std::memcpy(pptr(), s, static_cast<std::size_t>(n));
    pbump(static_cast<int>(n));
    return n;
  }
  int sync() override { return drain() ? 0 : -1; }

 private:
  int fd_;
  int error_ = 0;
  std::vector<char> data_;
};

std::string temporaryPathBeside(const std::string& target) {
  const fs::path p(target);
  const std::string name =
      fmt::format(".{}.tmp.{}.{}", p.filename().string(), ::getpid(), g_counter.fetch_add(1));
  return (p.parent_path() / name).string();
}

void renameOver(const std::string& from, const std::string& to) {
  if (std::rename(from.c_str(), to.c_str()) != 0) {
    const int err = errno;
    throw IoError(
        fmt::format("cannot write {}: rename from {} failed: {}", to, from, describe(err)));
  }
}

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  struct stat st {};
  in_place_ = ::stat(path_.c_str(), &st) == 0 && !S_ISREG(st.st_mode);
  if (in_place_) {
    if (S_ISDIR(st.st_mode))
      throw IoError(fmt::format("cannot write {}: it is a directory", path_));
    temp_ = path_;
    fd_ = ::open(path_.c_str(), O_WRONLY | O_CLOEXEC);
  } else {
    temp_ = temporaryPathBeside(path_);
    fd_ = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  }
  if (fd_ < 0) {
    const int err = errno;
    throw IoError(fmt::format("cannot write {}: {}", path_, describe(err)));
  }
  buf_ = std::make_unique<Buffer>(fd_);
  stream_ = std::make_unique<std::ostream>(buf_.get());
}

AtomicFile::~AtomicFile() {
  if (!done_) discard();
}

void AtomicFile::discard() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (!in_place_) ::unlink(temp_.c_str());
  done_ = true;
}

void AtomicFile::fail(const std::string& what, int err) {
  discard();
  throw IoError(fmt::format("cannot write {}: {}{}", path_, what, describe(err)));
}

std::ostream& AtomicFile::stream() { return *stream_; }

void AtomicFile::write(std::string_view bytes) {
  stream_->write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  check();
}

void AtomicFile::check() const {
  if (buf_->error() != 0) {
    throw IoError(fmt::format("cannot write {}: {}", path_, describe(buf_->error())));
  }
  if (!*stream_) throw IoError(fmt::format("cannot write {}: stream error", path_));
}

void AtomicFile::commit() {
  if (done_) throw IoError(fmt::format("cannot write {}: already committed or discarded", path_));
  if (buf_->error() != 0) fail("", buf_->error());
  if (!buf_->drain()) fail("", buf_->error());
  if (!*stream_) fail("", EIO);
  if (!in_place_ && ::fsync(fd_) != 0) fail("fsync: ", errno);
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) fail("close: ", errno);
  if (!in_place_ && std::rename(temp_.c_str(), path_.c_str()) != 0) fail("rename: ", errno);
  done_ = true;
}

void writeFileAtomically(const std::string& path, std::string_view bytes) {
  AtomicFile f(path);
  f.write(bytes);
  f.commit();
}

}  // namespace swarmplan
