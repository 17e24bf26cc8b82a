#include "swarmplan/runtime/tracked_vehicle.h"

#include <algorithm>
#include <cmath>

#include "swarmplan/sim/flat_reference.h"

namespace swarmplan::runtime {
namespace {

sim::QuadState restAt(const Vec3& p) {
  sim::QuadState s;
  s.position = p;
  return s;
}

sim::VehicleSimulatorOptions simOptions(double rate_hz) {
  sim::VehicleSimulatorOptions o;
  o.control_rate_hz = rate_hz;
  return o;
}

}  // namespace

TrackedVehicle::TrackedVehicle(const sim::VehicleParams& params,
                               const sim::Se3ControllerOptions& controller, const Vec3& start,
                               TimeS t0_s, double control_rate_hz)
    : vehicle_(params, controller, restAt(start), t0_s, simOptions(control_rate_hz)) {}

int TrackedVehicle::advanceTo(TimeS now_s, const traj::UniformBspline& reference, int max_steps) {
  const double h = vehicle_.periodS();
  int steps = 0;
  while (vehicle_.time() + h <= now_s + 1e-9) {
    if (steps >= max_steps) break;  // catch up over the next calls
    const sim::FlatReference ref = sim::flatReference(reference, vehicle_.time());
    jerk_integral_ += ref.jerk.squaredNorm() * h;
    max_tracking_error_ =
        std::max(max_tracking_error_, (vehicle_.state().position - ref.position).norm());
    vehicle_.step(ref);
    ++steps;
  }
  max_lag_s_ = std::max(max_lag_s_, now_s - vehicle_.time());
  return steps;
}

}  // namespace swarmplan::runtime
