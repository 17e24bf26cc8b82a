#include "swarmplan/setup/delay_parameters.h"

namespace swarmplan::setup {

double maxNetworkDelayS(const config::NetworkSpec& net) {
  const double jitter = net.jitter == config::JitterKind::kNone     ? 0.0
                        : net.jitter == config::JitterKind::kNormal ? 3.0 * net.jitter_ms
                                                                    : net.jitter_ms;
  return (net.delay_ms + jitter) * 1e-3;
}

double deltaDcS(const config::Scenario& s) {
  if (s.planner.mode == swarm::DelayMode::kNone) return 0.0;
  if (s.planner.delta_dc_ms) return *s.planner.delta_dc_ms * 1e-3;
  // δ_DC = the largest one-way delay + 50 ms: how long a new trajectory waits in the Delay
  // Check (Alg. 3) before it is committed.
  return maxNetworkDelayS(s.network) + 0.05;
}

double tMaxS(const config::Scenario& s) {
  if (s.planner.t_max_ms) return *s.planner.t_max_ms * 1e-3;
  // t_max = horizon_m / v_max: the CDD set's x_max = v_max·t_max is then the planning horizon.
  return s.planner.horizon_m / s.vehicle.v_max_mps;
}

}  // namespace swarmplan::setup
