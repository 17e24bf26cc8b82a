// One simulated vehicle: SE(3) controller in the loop with the RK4-integrated quadrotor model.
// Clock-free: time advances only through step()/runUntil(), in whole control periods.
//
// Each control period: the controller is evaluated once at the period's start time, its thrust and
// moment are held (zero-order hold) while the dynamics are integrated over the period in
// `integration_substeps` equal RK4 steps.
#pragma once

#include <cstdint>
#include <functional>

#include "swarmplan/common/types.h"
#include "swarmplan/sim/quadrotor_dynamics.h"
#include "swarmplan/sim/se3_controller.h"

namespace swarmplan::sim {

struct VehicleSimulatorOptions {
  double control_rate_hz = 500.0;  // controller (and zero-order hold) rate
  int integration_substeps = 1;    // RK4 steps per control period

  /// Throws UsageError for a non-positive rate or substep count.
  void validate() const;
};

/// The reference trajectory as a function of (simulated) time.
using ReferenceFn = std::function<FlatReference(TimeS)>;

class VehicleSimulator {
 public:
  VehicleSimulator(const VehicleParams& params, const Se3ControllerOptions& controller_options,
                   const QuadState& initial_state, TimeS start_time_s,
                   const VehicleSimulatorOptions& options = {});

  /// One control period tracking `ref` (the reference sampled at time()).
  void step(const FlatReference& ref);
  /// Steps while a whole period still fits before t_end_s (within 1e-9 s); returns the number
  /// of periods taken. The reference is sampled at each period's start time.
  std::int64_t runUntil(TimeS t_end_s, const ReferenceFn& ref);

  /// start_time + steps * period (no accumulated rounding).
  [[nodiscard]] TimeS time() const {
    return start_time_s_ + static_cast<double>(steps_) * period_s_;
  }
  [[nodiscard]] double periodS() const { return period_s_; }
  [[nodiscard]] std::int64_t steps() const { return steps_; }
  [[nodiscard]] const QuadState& state() const { return state_; }
  /// Controller output of the last period (default-constructed before the first step).
  [[nodiscard]] const Se3ControllerOutput& lastControl() const { return last_control_; }
  [[nodiscard]] const QuadrotorDynamics& dynamics() const { return dynamics_; }
  [[nodiscard]] const Se3Controller& controller() const { return controller_; }

 private:
  QuadrotorDynamics dynamics_;
  Se3Controller controller_;
  VehicleSimulatorOptions options_;
  QuadState state_;
  TimeS start_time_s_;
  double period_s_;
  std::int64_t steps_ = 0;
  Se3ControllerOutput last_control_;
};

}  // namespace swarmplan::sim
