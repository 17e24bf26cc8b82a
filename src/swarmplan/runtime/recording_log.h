// The launcher's write-ahead log (DIR/recording.log): every state and trajectory the recorder
// accepts is appended as it arrives, one JSON object per line, and the file is flushed to the
// kernel every flush period, so that a launcher killed at any instant (SIGKILL, OOM) leaves
// everything up to the last flush on disk. `swarmplan launch --recover DIR` completes the run
// directory from it; a finished launch removes it after summary.json is in place.
//
//   {"s":[id,stamp,x,y,z,vx,vy,vz,status]}   a DroneState
//   {"t":{...}}                             a trajectory message (traj::toJson)
//   {"c":{...}}                             the recorder's counters so far (the last one counts)
//
// A line cut short by the kill (the tail) is ignored by the reader and counted.
#pragma once

#include <cstdint>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "swarmplan/common/types.h"

namespace swarmplan::runtime {

struct LoggedState {
  int id = 0;
  double stamp_s = 0.0;
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  int status = 0;  ///< DroneStateMsg::Status as a number
};

class RecordingLogWriter {
 public:
  /// Creates (truncates) `path`. Throws IoError when it cannot.
  explicit RecordingLogWriter(const std::string& path, double flush_period_s = 0.2);
  ~RecordingLogWriter();  ///< flushes and closes
  RecordingLogWriter(const RecordingLogWriter&) = delete;
  RecordingLogWriter& operator=(const RecordingLogWriter&) = delete;

  void state(const LoggedState& s);
  void trajectory(const nlohmann::json& msg);
  void counters(const nlohmann::json& c);
  /// Flushes when flush_period_s passed since the last flush (now: any monotonic clock).
  void flushIfDue(double now_s);
  void flush();
  /// The first write error ("" when none); writing stops after it.
  [[nodiscard]] const std::string& error() const { return error_; }
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  void line(const std::string& text);
  std::string path_;
  std::FILE* file_ = nullptr;
  double period_s_;
  double last_flush_s_ = -1e300;
  std::string error_;
};

struct RecordingLog {
  std::vector<LoggedState> states;
  std::vector<nlohmann::json> trajectories;  ///< in arrival order
  nlohmann::json counters;                   ///< the last {"c": ...} (null when none)
  std::uint64_t lines = 0;
  std::uint64_t bad_lines = 0;  ///< unreadable (a torn tail, or damage)
};

/// Reads a log written by RecordingLogWriter. Throws IoError when the file cannot be opened.
[[nodiscard]] RecordingLog readRecordingLog(const std::string& path);

}  // namespace swarmplan::runtime
