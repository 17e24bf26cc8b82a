#include "swarmplan/runtime/recording_log.h"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "swarmplan/common/atomic_file.h"

namespace swarmplan::runtime {

RecordingLogWriter::RecordingLogWriter(const std::string& path, double flush_period_s)
    : path_(path), period_s_(flush_period_s) {
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) {
    throw IoError(fmt::format("{}: cannot create the recording log: {}", path,
                              std::strerror(errno)));
  }
}

RecordingLogWriter::~RecordingLogWriter() {
  if (file_ != nullptr) {
    flush();
    std::fclose(file_);
  }
}

void RecordingLogWriter::line(const std::string& text) {
  if (!error_.empty()) return;
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size() ||
      std::fputc('\n', file_) == EOF) {
    error_ = fmt::format("{}: writing the recording log failed: {}", path_, std::strerror(errno));
  }
}

void RecordingLogWriter::state(const LoggedState& s) {
  const Vec3& p = s.position;
  const Vec3& v = s.velocity;
  line(fmt::format(R"({{"s":[{},{},{},{},{},{},{},{},{}]}})", s.id, s.stamp_s, p.x(), p.y(), p.z(),
                   v.x(), v.y(), v.z(), s.status));
}

void RecordingLogWriter::trajectory(const nlohmann::json& msg) {
  line(nlohmann::json{{"t", msg}}.dump());
}

void RecordingLogWriter::counters(const nlohmann::json& c) { line(nlohmann::json{{"c", c}}.dump()); }

void RecordingLogWriter::flushIfDue(double now_s) {
  if (now_s - last_flush_s_ < period_s_) return;
  last_flush_s_ = now_s;
  flush();
}

void RecordingLogWriter::flush() {
  if (error_.empty() && std::fflush(file_) != 0) {
    error_ = fmt::format("{}: writing the recording log failed: {}", path_, std::strerror(errno));
  }
}

namespace {

bool readState(const nlohmann::json& a, LoggedState* s) {
  if (!a.is_array() || a.size() != 9) return false;
  for (const auto& x : a) {
    if (!x.is_number()) return false;
  }
  s->id = a[0].get<int>();
  s->stamp_s = a[1].get<double>();
  s->position = Vec3(a[2].get<double>(), a[3].get<double>(), a[4].get<double>());
  s->velocity = Vec3(a[5].get<double>(), a[6].get<double>(), a[7].get<double>());
  s->status = a[8].get<int>();
  return true;
}

}  // namespace

RecordingLog readRecordingLog(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError(fmt::format("{}: cannot open the recording log", path));
  RecordingLog log;
  std::string text;
  while (std::getline(in, text)) {
    ++log.lines;
    const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
    LoggedState s;
    if (j.is_object() && j.size() == 1 && j.contains("s") && readState(j["s"], &s)) {
      log.states.push_back(s);
    } else if (j.is_object() && j.size() == 1 && j.contains("t") && j["t"].is_object()) {
      log.trajectories.push_back(j["t"]);
    } else if (j.is_object() && j.size() == 1 && j.contains("c") && j["c"].is_object()) {
      log.counters = j["c"];
    } else {
      ++log.bad_lines;
    }
  }
  return log;
}

}  // namespace swarmplan::runtime
