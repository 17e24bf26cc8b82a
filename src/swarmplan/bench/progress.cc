#include "swarmplan/bench/progress.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>

namespace swarmplan::bench {
namespace {

double nowS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

std::string formatDuration(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  if (s >= 3600) return fmt::format("{}h{:02d}m", s / 3600, (s % 3600) / 60);
  if (s >= 60) return fmt::format("{}m{:02d}s", s / 60, s % 60);
  return fmt::format("{}s", s);
}

ProgressReporter::ProgressReporter(std::FILE* out, int total, int already_done, bool bar)
    : out_(out), total_(total), done_(already_done), bar_(bar), start_s_(nowS()) {
  if (bar_) drawBar("");
}

void ProgressReporter::finished(const std::string& label, const std::string& status,
                                double wall_s) {
  ++done_;
  ++done_this_session_;
  if (bar_) {
    drawBar(fmt::format("{}: {}", label, status));
  } else {
    fmt::print(out_, "[{}/{}] {}: {} ({:.1f} s)\n", done_, total_, label, status, wall_s);
  }
  std::fflush(out_);
}

void ProgressReporter::drawBar(const std::string& last) {
  constexpr int kWidth = 30;
  const double frac = total_ > 0 ? static_cast<double>(done_) / total_ : 1.0;
  const int filled = static_cast<int>(std::floor(frac * kWidth));
  const double elapsed = nowS() - start_s_;
  std::string eta = "?";
  if (done_this_session_ > 0) {
    eta = formatDuration(elapsed / done_this_session_ * (total_ - done_));
  }
  std::string text = fmt::format("\r[{}{}] {}/{} {:5.1f}%  elapsed {}  ETA {}  {}",
                                 std::string(static_cast<std::size_t>(filled), '#'),
                                 std::string(static_cast<std::size_t>(kWidth - filled), '.'), done_,
                                 total_, 100.0 * frac, formatDuration(elapsed), eta, last);
  if (text.size() > 119) text.resize(119);
  fmt::print(out_, "{}\033[K", text);
  std::fflush(out_);
}

void ProgressReporter::close() {
  if (bar_) fmt::print(out_, "\n");
  std::fflush(out_);
}

}  // namespace swarmplan::bench
