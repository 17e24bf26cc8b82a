#include "swarmplan/sim/vehicle_simulator.h"

#include <cmath>

#include "swarmplan/common/check.h"

namespace swarmplan::sim {

void VehicleSimulatorOptions::validate() const {
  SP_CHECK(std::isfinite(control_rate_hz) && control_rate_hz > 0.0,
           "control_rate_hz must be > 0, got {}", control_rate_hz);
  SP_CHECK(integration_substeps >= 1, "integration_substeps must be >= 1, got {}",
           integration_substeps);
}

VehicleSimulator::VehicleSimulator(const VehicleParams& params,
                                   const Se3ControllerOptions& controller_options,
                                   const QuadState& initial_state, TimeS start_time_s,
                                   const VehicleSimulatorOptions& options)
    : dynamics_(params),
      controller_(params, controller_options),
      options_(options),
      state_(initial_state),
      start_time_s_(start_time_s),
      period_s_(0.0) {
  options_.validate();
  SP_CHECK(std::isfinite(start_time_s), "start_time_s must be finite, got {}", start_time_s);
  period_s_ = 1.0 / options_.control_rate_hz;
}

void VehicleSimulator::step(const FlatReference& ref) {
  last_control_ = controller_.compute(state_, ref);
  const double h = period_s_ / options_.integration_substeps;
  for (int i = 0; i < options_.integration_substeps; ++i) {
    state_ = dynamics_.step(state_, last_control_.input, h);
  }
  ++steps_;
}

std::int64_t VehicleSimulator::runUntil(TimeS t_end_s, const ReferenceFn& ref) {
  SP_CHECK(static_cast<bool>(ref), "runUntil needs a reference function");
  constexpr double kSlackS = 1e-9;
  std::int64_t taken = 0;
  while (time() + period_s_ <= t_end_s + kSlackS) {
    step(ref(time()));
    ++taken;
  }
  return taken;
}

}  // namespace swarmplan::sim
