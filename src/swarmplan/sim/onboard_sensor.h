// What a drone senses on board, driven by the swarm simulator in simulated time (the sensor has
// no clock of its own; it sees only the vehicle's simulated state).
#pragma once

#include <optional>

#include "swarmplan/common/types.h"
#include "swarmplan/sim/quadrotor_dynamics.h"
#include "swarmplan/traj/uniform_bspline.h"

namespace swarmplan::sim {

class OnboardSensor {
 public:
  virtual ~OnboardSensor() = default;
  /// Time between two frames, simulated seconds (> 0).
  [[nodiscard]] virtual double periodS() const = 0;
  /// Called once before the drone's first plan, with its initial state at t0.
  virtual void initialize(TimeS t0, const QuadState& state) = 0;
  /// One frame at simulated time t from the vehicle's actual state, before the agent steps at t.
  virtual void sense(TimeS t, const QuadState& state) = 0;
  /// The first time in [t, end] at which what was sensed so far says `trajectory` is unsafe, or
  /// nothing when it is safe (the simulator then tells the agent, which replans or brakes).
  /// Called after every sense().
  [[nodiscard]] virtual std::optional<TimeS> firstUnsafeTime(const traj::UniformBspline& trajectory,
                                                             TimeS t) = 0;
};

}  // namespace swarmplan::sim
