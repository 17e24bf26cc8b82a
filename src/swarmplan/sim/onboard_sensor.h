// What a drone senses on board, driven by the swarm simulator in simulated time (the sensor has
// no clock of its own; it sees only the vehicle's simulated state).
#pragma once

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
  /// True when what was sensed so far says `trajectory` is unsafe from time t on (the simulator
  /// then asks the agent to replan at once). Called after every sense().
  [[nodiscard]] virtual bool blocks(const traj::UniformBspline& trajectory, TimeS t) = 0;
};

}  // namespace swarmplan::sim
