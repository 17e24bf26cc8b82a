#include "swarmplan/sim/swarm_world.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <optional>

#include "swarmplan/common/check.h"
#include "swarmplan/map/obstacles.h"
#include "swarmplan/sim/flat_reference.h"
#include "swarmplan/sim/obstacle_index.h"
#include "swarmplan/sim/thread_pool.h"
#include "swarmplan/sim/vehicle_simulator.h"

namespace swarmplan::sim {
namespace {

using MsgPtr = SwarmWorld::MsgPtr;

/// One run of the loop: the vehicles and per-drone scratch, and the period's stages.
class RunLoop {
 public:
  RunLoop(const SwarmWorldOptions& options, std::vector<SwarmMember>& members,
          comm::SimNetwork<MsgPtr>& network, SwarmRecorder* recorder,
          const std::vector<map::Obstacle>* obstacles)
      : members_(members),
        network_(network),
        recorder_(recorder),
        obstacles_(obstacles != nullptr && !obstacles->empty() ? obstacles : nullptr),
        n_(members.size()),
        h_(1.0 / options.control_rate_hz),
        pool_(poolThreads(options.threads, members.size())),
        frames_(n_, 0),
        weights_(n_),
        inboxes_(n_),
        outboxes_(n_),
        due_(n_),
        plans_(n_) {
    VehicleSimulatorOptions vopt;
    vopt.control_rate_hz = options.control_rate_hz;
    vehicles_.reserve(n_);
    for (const auto& m : members_) {
      QuadState s;
      s.position = m.start;
      s.rotation = Eigen::AngleAxisd(m.start_yaw_rad, Vec3::UnitZ()).toRotationMatrix();
      vehicles_.emplace_back(m.vehicle, options.controller, s, 0.0, vopt);
      headings_.emplace_back(m.heading.value_or(HeadingOptions{}), m.start_yaw_rad);
    }
    jerk_integral_.assign(n_, 0.0);
    max_tracking_error_.assign(n_, 0.0);
    order_.reserve(n_);
    if (obstacles_ != nullptr) {
      clearance_.assign(n_, 0.0);
      obstacle_index_.emplace(*obstacles_);
      heavy_metrics_ = n_ >= kHeavyMetricsDrones;
    }
    pool_.parallelFor(n_, [&](std::size_t i) {
      measureClearance(i);
      OnboardSensor* sensor = members_[i].sensor.get();
      if (sensor == nullptr) return;
      SP_CHECK(sensor->periodS() > 0.0, "sensor period {} s must be > 0", sensor->periodS());
      sensor->initialize(0.0, vehicles_[i].state());
    });
  }

  [[nodiscard]] int threads() const { return pool_.threads(); }
  [[nodiscard]] const QuadState& state(std::size_t i) const { return vehicles_[i].state(); }
  std::vector<double>& jerkIntegral() { return jerk_integral_; }
  std::vector<double>& maxTrackingError() { return max_tracking_error_; }
  /// Each vehicle's signed obstacle distance now (for MetricsAccumulator::add; empty without
  /// obstacles).
  [[nodiscard]] const std::vector<double>& clearance() const { return clearance_; }

  /// One control period from t: sensing, the agents' steps and the network, the vehicles.
  void period(double t) {
    if (network_.limitedRange()) {  // the radio range: who hears whom at t
      positions_.resize(n_);
      for (std::size_t i = 0; i < n_; ++i) positions_[i] = vehicles_[i].state().position;
      network_.setPositions(positions_);
    }
    sense(t);
    if (t + network_.minPossibleDelayS() > t) {
      stepDelayed(t);
    } else {
      stepZeroDelay(t);
    }
  }

 private:
  /// Drones from which the metrics' obstacle distances (a few obstacles each, through the index)
  /// alone are worth a batch.
  static constexpr std::size_t kHeavyMetricsDrones = 256;

  static int poolThreads(int threads, std::size_t drones) {
    SP_CHECK(threads >= 0, "threads must be >= 0 (0: one per core), got {}", threads);
    const int t = threads > 0 ? threads : hardwareThreads();
    return static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(t), drones));
  }

  /// The drones whose frame is due sense, in parallel. Frame f is due at f * period (frame 0 is
  /// the initial scan), within half a control period.
  void sense(double t) {
    sensing_.clear();
    for (std::size_t i = 0; i < n_; ++i) {
      const OnboardSensor* sensor = members_[i].sensor.get();
      if (sensor != nullptr &&
          t + 0.5 * h_ >= static_cast<double>(frames_[i] + 1) * sensor->periodS()) {
        sensing_.push_back(i);
      }
    }
    pool_.parallelFor(sensing_.size(), [&](std::size_t j) {
      const std::size_t i = sensing_[j];
      OnboardSensor* sensor = members_[i].sensor.get();
      sensor->sense(t, vehicles_[i].state());
      ++frames_[i];
      if (const auto unsafe = sensor->firstUnsafeTime(members_[i].agent->committed(), t)) {
        members_[i].agent->onTrajectoryUnsafe(t, *unsafe);
      }
    });
  }

  /// Nothing sent at t is due at t: the drones step independently (each copies its messages
  /// out of the shared payloads itself), then their messages go out in drone order.
  void stepDelayed(double t) {
    for (std::size_t i = 0; i < n_; ++i) due_[i] = network_.popDueFor(static_cast<int>(i), t);
    const std::size_t busy = schedule([&](std::size_t i) {
      return members_[i].agent->mayPlanAt(t) ? 2 : (due_[i].empty() ? 0 : 1);
    });
    forDrones(busy, [&](std::size_t i) {
      inboxes_[i].clear();
      for (const auto& d : due_[i]) inboxes_[i].push_back(*d.payload);
      due_[i].clear();
      outboxes_[i] = members_[i].agent->step(t, inboxes_[i]);
      fly(i, t);
    });
    for (std::size_t i = 0; i < n_; ++i) {
      publish(i, t, outboxes_[i]);
      if (recorder_ != nullptr) recorder_->onStepped(i, t);
    }
  }

  /// A zero-delay link: drone j receives at t what drones i < j sent at t, so receiving, the
  /// step up to its plan call and sending stay in drone order; the plans run in parallel.
  void stepZeroDelay(double t) {
    for (std::size_t i = 0; i < n_; ++i) {
      inboxes_[i].clear();
      for (auto& d : network_.popDueFor(static_cast<int>(i), t)) inboxes_[i].push_back(*d.payload);
      swarm::Agent::StepStart start = members_[i].agent->beginStep(t, inboxes_[i]);
      publish(i, t, start.publish);
      plans_[i] = std::move(start.plan);
    }
    const std::size_t busy = schedule([&](std::size_t i) { return plans_[i] ? 2 : 0; });
    forDrones(busy, [&](std::size_t i) {
      if (plans_[i]) {
        swarm::Agent& agent = *members_[i].agent;
        agent.finishPlan(agent.runPlan(*plans_[i]));
        plans_[i].reset();
      }
      fly(i, t);
    });
    if (recorder_ != nullptr) {
      for (std::size_t i = 0; i < n_; ++i) recorder_->onStepped(i, t);
    }
  }

  /// Which thread runs a drone's work never changes what it computes, so the schedule is free:
  /// orders the drones by weight (2: may plan, so the longest tasks are taken first; 1: has
  /// messages; 0: neither) into order_ and returns how many weigh > 0.
  template <class Weight>
  std::size_t schedule(const Weight& weight) {
    std::size_t busy = 0;
    for (std::size_t i = 0; i < n_; ++i) {
      weights_[i] = weight(i);
      if (weights_[i] > 0) ++busy;
    }
    order_.clear();
    for (int w = 2; w >= 0; --w) {
      for (std::size_t i = 0; i < n_; ++i) {
        if (weights_[i] == w) order_.push_back(i);
      }
    }
    return busy;
  }
  /// body(i) for every drone: on the pool in order_ when at least two drones have work (or the
  /// metrics' obstacle distances are much work), else on this thread (waking the workers costs
  /// more than a few cheap steps, and on loaded cores a worker that is not scheduled at once
  /// would hold the period up).
  template <class Body>
  void forDrones(std::size_t busy, const Body& body) {
    if (busy >= 2 || heavy_metrics_) {
      pool_.parallelFor(n_, [&](std::size_t j) { body(order_[j]); });
    } else {
      for (std::size_t i = 0; i < n_; ++i) body(i);
    }
  }

  /// Drone i's vehicle tracks its committed trajectory for one period from t.
  void fly(std::size_t i, double t) {
    const traj::UniformBspline& committed = members_[i].agent->committed();
    FlatReference ref = flatReference(committed, t, headings_[i].yaw());
    if (members_[i].heading) {
      ref.yaw_rate =
          headings_[i].rateTowards(committed.velocity(t + members_[i].heading->lookahead_s));
      headings_[i].advance(ref.yaw_rate, h_);
    }
    jerk_integral_[i] += ref.jerk.squaredNorm() * h_;
    max_tracking_error_[i] =
        std::max(max_tracking_error_[i], (vehicles_[i].state().position - ref.position).norm());
    vehicles_[i].step(ref);
    measureClearance(i);
  }

  void measureClearance(std::size_t i) {
    if (obstacles_ != nullptr) {
      clearance_[i] = obstacle_index_->signedDistance(vehicles_[i].state().position);
    }
  }

  /// Drone i's messages of its step at t into the network (calling thread, drone order).
  void publish(std::size_t i, double t, std::vector<traj::TrajectoryMsg>& msgs) {
    for (auto& msg : msgs) {
      if (recorder_ != nullptr) recorder_->onPublish(msg);
      network_.send(static_cast<int>(i), t,
                    std::make_shared<const traj::TrajectoryMsg>(std::move(msg)));
    }
    msgs.clear();
  }

  std::vector<SwarmMember>& members_;
  comm::SimNetwork<MsgPtr>& network_;
  SwarmRecorder* recorder_;
  const std::vector<map::Obstacle>* obstacles_;  // null when there are none
  std::optional<ObstacleIndex> obstacle_index_;  // over *obstacles_: map::signedDistance, faster
  std::size_t n_;
  double h_;
  ThreadPool pool_;
  std::vector<VehicleSimulator> vehicles_;
  std::vector<HeadingReference> headings_;
  std::vector<std::int64_t> frames_;  // frames sensed after initialize()
  std::vector<double> jerk_integral_;
  std::vector<double> max_tracking_error_;
  std::vector<double> clearance_;
  bool heavy_metrics_ = false;
  std::vector<std::size_t> sensing_;
  std::vector<Vec3> positions_;  // the vehicles' at the start of the period (radio range)
  std::vector<std::size_t> order_;
  std::vector<int> weights_;
  std::vector<std::vector<traj::TrajectoryMsg>> inboxes_, outboxes_;
  std::vector<std::vector<comm::Delivery<MsgPtr>>> due_;
  std::vector<std::optional<planner::PlanRequest>> plans_;
};

}  // namespace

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
  RunLoop loop(options_, members_, network_, recorder, obstacles_);
  std::vector<Vec3> goals;
  std::vector<double> radii;
  for (const auto& m : members_) {
    goals.push_back(m.agent->options().goal);
    radii.push_back(m.agent->options().radius_m);
  }
  analysis::MetricsAccumulator metrics(goals, radii, obstacles_, options_.metrics);

  analysis::StateSample sample;
  sample.positions.resize(n);
  sample.velocities.resize(n);
  const auto max_steps = static_cast<std::int64_t>(std::ceil(options_.time_limit_s / h));
  std::int64_t k = 0;
  for (;; ++k) {
    const double t = static_cast<double>(k) * h;
    for (std::size_t i = 0; i < n; ++i) {
      sample.positions[i] = loop.state(i).position;
      sample.velocities[i] = loop.state(i).velocity;
    }
    sample.t_s = t;
    metrics.add(t, sample.positions, sample.velocities, loop.clearance());
    if (recorder != nullptr && k % log_every == 0) recorder->onState(sample);
    const analysis::SwarmMetrics& now_metrics = metrics.current();
    if (now_metrics.allReachedGoal() || k >= max_steps) {
      if (recorder != nullptr && k % log_every != 0) recorder->onState(sample);  // the last state
      break;
    }
    if (progress && k % static_cast<std::int64_t>(options_.control_rate_hz) == 0) progress(t);
    loop.period(t);
  }
  SwarmRunResult result;
  result.metrics = metrics.result();
  result.sim_time_s = static_cast<double>(k) * h;
  result.steps = k;
  result.jerk_integral_m2ps5 = std::move(loop.jerkIntegral());
  result.max_tracking_error_m = std::move(loop.maxTrackingError());
  result.network = network_.stats();
  result.max_network_delay_s = network_.maxPossibleDelayS();
  result.threads = loop.threads();
  return result;
}

}  // namespace swarmplan::sim
