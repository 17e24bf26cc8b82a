#include "swarmplan/run/single_flight.h"

#include <algorithm>
#include <limits>

#include "swarmplan/planner/planner.h"
#include "swarmplan/planner/recording_planner.h"
#include "swarmplan/setup/drone_options.h"
#include "swarmplan/setup/world_maps.h"
#include "swarmplan/swarm/agent.h"

namespace swarmplan::run {
SingleFlight flySingle(const config::Scenario& s, int agent_index, double step_s,
                       const std::function<double()>& clock) {
  const setup::WorldMaps maps = setup::buildMaps(s);
  planner::Planner planner(setup::plannerOptions(s), maps.inflated.get(), maps.esdf.get(), clock);
  planner.setCheckField(maps.exact.get());
  SingleFlight flight;
  planner::RecordingPlanner recording(&planner, nullptr, &flight.plans);
  swarm::AgentOptions ao = setup::agentOptions(s, agent_index);
  ao.delay_check.mode = swarm::DelayMode::kNone;
  ao.delay_check.window_s = 0.0;
  ao.plan_budget_s = step_s;
  const Vec3 start = s.agents.at(static_cast<std::size_t>(agent_index)).start;
  swarm::Agent agent(ao, start, 0.0, &recording, [](const planner::PlanResult&) { return 0.0; });
  flight.min_clearance_m = std::numeric_limits<double>::infinity();
  const auto steps = static_cast<long>(s.simulation.time_limit_s / step_s);
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * step_s;
    const int commits_before = agent.stats().commits;
    agent.step(t, {});
    if (agent.stats().commits != commits_before) flight.committed.push_back(agent.committed());
    const auto& c = agent.committed();
    SingleFlightSample sample{t, c.position(t), c.velocity(t), c.acceleration(t)};
    flight.samples.push_back(sample);
    flight.max_speed_mps = std::max(flight.max_speed_mps, sample.velocity.norm());
    flight.max_acceleration_mps2 =
        std::max(flight.max_acceleration_mps2, sample.acceleration.norm());
    if (!s.world.obstacles.empty()) {
      flight.min_clearance_m =
          std::min(flight.min_clearance_m, map::signedDistance(s.world.obstacles, sample.position));
    }
    if ((sample.position - ao.goal).norm() <= s.simulation.goal_tolerance_m) {
      flight.reached_goal = true;
      flight.travel_time_s = t;
      break;
    }
  }
  if (!flight.reached_goal) flight.travel_time_s = s.simulation.time_limit_s;
  return flight;
}

}  // namespace swarmplan::run
