#include "swarmplan/sim/swarm_world.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <optional>

#include "swarmplan/common/check.h"
#include "swarmplan/sim/flat_reference.h"
#include "swarmplan/sim/thread_pool.h"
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
  SP_CHECK(options_.threads >= 0, "threads must be >= 0 (0: one per core), got {}",
           options_.threads);
  const int threads = options_.threads > 0 ? options_.threads : hardwareThreads();
  ThreadPool pool(static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(threads), n)));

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
  }
  pool.parallelFor(n, [&](std::size_t i) {
    OnboardSensor* sensor = members_[i].sensor.get();
    if (sensor == nullptr) return;
    SP_CHECK(sensor->periodS() > 0.0, "sensor period {} s must be > 0", sensor->periodS());
    sensor->initialize(0.0, vehicles[i].state());
  });
  analysis::MetricsAccumulator metrics(goals, radii, obstacles_, options_.metrics);
  SwarmRunResult result;
  result.jerk_integral_m2ps5.assign(n, 0.0);
  result.max_tracking_error_m.assign(n, 0.0);
  result.threads = pool.threads();

  // Drone i's vehicle tracks its committed trajectory for one period from t.
  const auto fly = [&](std::size_t i, double t) {
    const traj::UniformBspline& committed = members_[i].agent->committed();
    FlatReference ref = flatReference(committed, t, headings[i].yaw());
    if (members_[i].heading) {
      ref.yaw_rate =
          headings[i].rateTowards(committed.velocity(t + members_[i].heading->lookahead_s));
      headings[i].advance(ref.yaw_rate, h);
    }
    result.jerk_integral_m2ps5[i] += ref.jerk.squaredNorm() * h;
    result.max_tracking_error_m[i] = std::max(result.max_tracking_error_m[i],
                                              (vehicles[i].state().position - ref.position).norm());
    vehicles[i].step(ref);
  };
  // Drone i's messages of its step at t into the network (calling thread, drone order).
  const auto publish = [&](std::size_t i, double t, std::vector<traj::TrajectoryMsg>& msgs) {
    for (auto& msg : msgs) {
      if (recorder != nullptr) recorder->onPublish(msg);
      network_.send(static_cast<int>(i), t,
                    std::make_shared<const traj::TrajectoryMsg>(std::move(msg)));
    }
    msgs.clear();
  };
  const auto receive = [&](std::size_t i, double t, std::vector<traj::TrajectoryMsg>& inbox) {
    inbox.clear();
    for (auto& d : network_.popDueFor(static_cast<int>(i), t)) inbox.push_back(*d.payload);
  };
  const double min_delay_s = network_.minPossibleDelayS();
  // Which thread runs a drone's work never changes what it computes, so the schedule is free:
  // the drones that may plan first (the longest tasks are taken first), then those with
  // messages, then the rest; a period with fewer than two of the first two kinds runs on this
  // thread alone (waking the workers costs more than a few cheap steps, and on loaded cores a
  // worker that is not scheduled at once would hold the period up).
  std::vector<std::size_t> order;
  order.reserve(n);
  std::vector<int> weights(n);
  // Orders the drones by weight (2: may plan, 1: has messages, 0: neither) into `order`; returns
  // how many have a weight > 0.
  const auto schedule = [&](const auto& weight) {
    std::size_t heavy = 0;
    for (std::size_t i = 0; i < n; ++i) {
      weights[i] = weight(i);
      if (weights[i] > 0) ++heavy;
    }
    order.clear();
    for (int w = 2; w >= 0; --w) {
      for (std::size_t i = 0; i < n; ++i) {
        if (weights[i] == w) order.push_back(i);
      }
    }
    return heavy;
  };
  const auto forDrones = [&](std::size_t heavy, const auto& body) {
    if (heavy >= 2) {
      pool.parallelFor(n, [&](std::size_t j) { body(order[j]); });
    } else {
      for (std::size_t i = 0; i < n; ++i) body(i);
    }
  };

  analysis::StateSample sample;
  sample.positions.resize(n);
  sample.velocities.resize(n);
  std::vector<std::vector<traj::TrajectoryMsg>> inboxes(n), outboxes(n);
  std::vector<std::vector<comm::Delivery<MsgPtr>>> due(n);
  std::vector<std::optional<planner::PlanRequest>> plans(n);
  std::vector<std::size_t> sensing;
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

    // Frame f is due at f * period (frame 0 is the initial scan); within half a control period.
    sensing.clear();
    for (std::size_t i = 0; i < n; ++i) {
      const OnboardSensor* sensor = members_[i].sensor.get();
      if (sensor != nullptr &&
          t + 0.5 * h >= static_cast<double>(frames[i] + 1) * sensor->periodS()) {
        sensing.push_back(i);
      }
    }
    pool.parallelFor(sensing.size(), [&](std::size_t j) {
      const std::size_t i = sensing[j];
      OnboardSensor* sensor = members_[i].sensor.get();
      sensor->sense(t, vehicles[i].state());
      ++frames[i];
      if (const auto unsafe = sensor->firstUnsafeTime(members_[i].agent->committed(), t)) {
        members_[i].agent->onTrajectoryUnsafe(t, *unsafe);
      }
    });

    if (t + min_delay_s > t) {
      // Nothing sent at t is due at t: the drones step independently (each copies its messages
      // out of the shared payloads itself).
      for (std::size_t i = 0; i < n; ++i) due[i] = network_.popDueFor(static_cast<int>(i), t);
      const std::size_t heavy = schedule([&](std::size_t i) {
        return members_[i].agent->mayPlanAt(t) ? 2 : (due[i].empty() ? 0 : 1);
      });
      forDrones(heavy, [&](std::size_t i) {
        inboxes[i].clear();
        for (const auto& d : due[i]) inboxes[i].push_back(*d.payload);
        due[i].clear();
        outboxes[i] = members_[i].agent->step(t, inboxes[i]);
        fly(i, t);
      });
      for (std::size_t i = 0; i < n; ++i) {
        publish(i, t, outboxes[i]);
        if (recorder != nullptr) recorder->onStepped(i, t);
      }
    } else {
      // A zero-delay link: drone j receives at t what drones i < j sent at t.
      for (std::size_t i = 0; i < n; ++i) {
        receive(i, t, inboxes[i]);
        swarm::Agent::StepStart start = members_[i].agent->beginStep(t, inboxes[i]);
        publish(i, t, start.publish);
        plans[i] = std::move(start.plan);
      }
      const std::size_t heavy = schedule([&](std::size_t i) { return plans[i] ? 2 : 0; });
      forDrones(heavy, [&](std::size_t i) {
        if (plans[i]) {
          swarm::Agent& agent = *members_[i].agent;
          agent.finishPlan(agent.runPlan(*plans[i]));
          plans[i].reset();
        }
        fly(i, t);
      });
      if (recorder != nullptr) {
        for (std::size_t i = 0; i < n; ++i) recorder->onStepped(i, t);
      }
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
