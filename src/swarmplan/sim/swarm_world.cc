#include "swarmplan/sim/swarm_world.h"

#include <Eigen/Geometry>
#include <cmath>

#include "swarmplan/common/check.h"
#include "swarmplan/sim/flat_reference.h"
#include "swarmplan/sim/vehicle_simulator.h"

namespace swarmplan::sim {

SwarmWorld::SwarmWorld(SwarmWorldOptions options, const comm::SimNetworkOptions& network,
                       std::vector<SwarmMember> members,
                       const std::vector<map::Obstacle>* obstacles)
    : options_(options), network_(network), members_(std::move(members)), obstacles_(obstacles) {
  SP_CHECK(!members_.empty(), "a swarm needs at least one drone");
  for (std::size_t i = 0; i < members_.size(); ++i) {
    SP_CHECK(members_[i].agent && members_[i].agent->options().id == static_cast<int>(i),
             "member {} must carry agent id {}", i, i);
    network_.addAgent(static_cast<int>(i));
  }
}

SwarmRunResult SwarmWorld::run(SwarmRecorder* recorder,
                               const std::function<void(double)>& progress) {
  const std::size_t n = members_.size();
  const double h = 1.0 / options_.control_rate_hz;
  const auto log_every =
      std::max<std::int64_t>(1, std::llround(options_.control_rate_hz / options_.log_rate_hz));
  VehicleSimulatorOptions vopt;
  vopt.control_rate_hz = options_.control_rate_hz;

  std::vector<VehicleSimulator> vehicles;
  std::vector<HeadingReference> headings;
  std::vector<Vec3> goals;
  std::vector<double> radii;
  std::vector<std::int64_t> frames(n, 0);  // frames sensed after initialize()
  vehicles.reserve(n);
  for (const auto& m : members_) {
    QuadState s;
    s.position = m.start;
    s.rotation = Eigen::AngleAxisd(m.start_yaw_rad, Vec3::UnitZ()).toRotationMatrix();
    vehicles.emplace_back(m.vehicle, options_.controller, s, 0.0, vopt);
    headings.emplace_back(m.heading.value_or(HeadingOptions{}), m.start_yaw_rad);
    goals.push_back(m.agent->options().goal);
    radii.push_back(m.agent->options().radius_m);
    if (m.sensor) {
      SP_CHECK(m.sensor->periodS() > 0.0, "sensor period {} s must be > 0", m.sensor->periodS());
      m.sensor->initialize(0.0, s);
    }
  }
  analysis::MetricsAccumulator metrics(goals, radii, obstacles_, options_.metrics);
  SwarmRunResult result;
  result.jerk_integral_m2ps5.assign(n, 0.0);
  result.max_tracking_error_m.assign(n, 0.0);

  analysis::StateSample sample;
  sample.positions.resize(n);
  sample.velocities.resize(n);
  std::vector<traj::TrajectoryMsg> inbox;
  const auto max_steps = static_cast<std::int64_t>(std::ceil(options_.time_limit_s / h));
  std::int64_t k = 0;
  for (;; ++k) {
    const double t = static_cast<double>(k) * h;
    for (std::size_t i = 0; i < n; ++i) {
      sample.positions[i] = vehicles[i].state().position;
      sample.velocities[i] = vehicles[i].state().velocity;
    }
    sample.t_s = t;
    metrics.add(t, sample.positions, sample.velocities);
    if (recorder != nullptr && k % log_every == 0) recorder->onState(sample);
    const analysis::SwarmMetrics& now_metrics = metrics.result();
    if (now_metrics.allReachedGoal() || k >= max_steps) {
      if (recorder != nullptr && k % log_every != 0) recorder->onState(sample);  // the last state
      break;
    }
    if (progress && k % static_cast<std::int64_t>(options_.control_rate_hz) == 0) progress(t);

    for (std::size_t i = 0; i < n; ++i) {
      OnboardSensor* sensor = members_[i].sensor.get();
      // Frame f is due at f * period (frame 0 is the initial scan); within half a control period.
      if (sensor != nullptr &&
          t + 0.5 * h >= static_cast<double>(frames[i] + 1) * sensor->periodS()) {
        sensor->sense(t, vehicles[i].state());
        ++frames[i];
        if (const auto unsafe = sensor->firstUnsafeTime(members_[i].agent->committed(), t)) {
          members_[i].agent->onTrajectoryUnsafe(t, *unsafe);
        }
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      inbox.clear();
      for (auto& d : network_.popDueFor(static_cast<int>(i), t)) inbox.push_back(*d.payload);
      for (auto& msg : members_[i].agent->step(t, inbox)) {
        if (recorder != nullptr) recorder->onPublish(msg);
        network_.send(static_cast<int>(i), t,
                      std::make_shared<const traj::TrajectoryMsg>(std::move(msg)));
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      const traj::UniformBspline& committed = members_[i].agent->committed();
      FlatReference ref = flatReference(committed, t, headings[i].yaw());
      if (members_[i].heading) {
        ref.yaw_rate =
            headings[i].rateTowards(committed.velocity(t + members_[i].heading->lookahead_s));
        headings[i].advance(ref.yaw_rate, h);
      }
      result.jerk_integral_m2ps5[i] += ref.jerk.squaredNorm() * h;
      result.max_tracking_error_m[i] = std::max(
          result.max_tracking_error_m[i], (vehicles[i].state().position - ref.position).norm());
      vehicles[i].step(ref);
    }
  }
  result.metrics = metrics.result();
  result.sim_time_s = static_cast<double>(k) * h;
  result.steps = k;
  result.network = network_.stats();
  result.max_network_delay_s = network_.maxPossibleDelayS();
  return result;
}

}  // namespace swarmplan::sim
