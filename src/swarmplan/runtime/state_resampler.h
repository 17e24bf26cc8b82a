// Onto a common time grid: the launcher's recorder receives each drone's DroneState stream at
// that drone's own instants (best effort, possibly with gaps); states.csv needs every drone at
// the same instants. Linear interpolation between a drone's bracketing samples; before its first
// sample a drone is at rest at its start; after its last one it is at rest where it was last
// seen (a finished drone at its goal), or, when a continuation is set (a drone whose process
// died mid-flight), it flies its last committed trajectory, which ends at rest: what the others
// assume of it (they keep that trajectory as an obstacle). Clock-free.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "swarmplan/analysis/states_csv.h"
#include "swarmplan/common/types.h"
#include "swarmplan/traj/uniform_bspline.h"

namespace swarmplan::runtime {

class StateResampler {
 public:
  explicit StateResampler(std::vector<Vec3> starts);

  /// One received state of `agent` (0..n-1) stamped t_s. Samples not later than the agent's
  /// last one (duplicates, reordering) and unknown agents are ignored; returns false for those.
  bool add(int agent, double t_s, const Vec3& position, const Vec3& velocity);

  /// After the last sample of `agent`, follow `spline` instead of resting.
  void setContinuation(int agent, traj::UniformBspline spline);

  /// Every drone at t0, t0 + 1/rate, ... up to t1 (inclusive within 1e-9).
  [[nodiscard]] std::vector<analysis::StateSample> resample(double t0_s, double t1_s,
                                                            double rate_hz) const;
  /// Latest stamp over all drones; t0 when nothing was received.
  [[nodiscard]] double lastStampS(double t0_s) const;
  [[nodiscard]] std::size_t samples(int agent) const;
  [[nodiscard]] std::size_t agents() const { return tracks_.size(); }

 private:
  struct Timed {
    double t_s;
    Vec3 p;
    Vec3 v;
  };
  void at(std::size_t agent, double t_s, std::size_t* cursor, Vec3* p, Vec3* v) const;

  std::vector<Vec3> starts_;
  std::vector<std::vector<Timed>> tracks_;
  std::vector<std::optional<traj::UniformBspline>> continuations_;
};

}  // namespace swarmplan::runtime
