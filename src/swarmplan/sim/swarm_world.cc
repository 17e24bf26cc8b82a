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
  [[nodiscard]] ThreadPool& pool() { return pool_; }
  [[nodiscard]] std::size_t size() const { return n_; }

  // --- Windows of periods (docs/design.md, "Parallel simulation") ---
  /// Starts a window at period k0 of at most `periods` periods: the drones' states now are its
  /// slot 0.
  void beginWindow(std::int64_t k0, std::int64_t periods) {
    k0_ = k0;
    const auto slots = static_cast<std::size_t>(periods) + 1;
    if (wpos_.size() < slots) {
      wpos_.resize(slots, std::vector<Vec3>(n_));
      wvel_.resize(slots, std::vector<Vec3>(n_));
      wclear_.resize(slots, std::vector<double>(clearance_.size()));
      wout_.resize(slots, std::vector<std::vector<traj::TrajectoryMsg>>(n_));
    }
    at_.assign(n_, k0);
    for (std::size_t i = 0; i < n_; ++i) record(i, 0);
  }
  /// Drone i's periods [its current one, to): sensing, receiving, its agent's step, its vehicle,
  /// each period's messages kept for publish(). Touches only drone i (and its network queue).
  void advance(std::size_t i, std::int64_t to) {
    for (std::int64_t p = at_[i]; p < to; ++p) {
      const double t = static_cast<double>(p) * h_;
      senseOne(i, t);
      std::vector<traj::TrajectoryMsg>& inbox = inboxes_[i];
      inbox.clear();
      for (auto& d : network_.popDueFor(static_cast<int>(i), t)) inbox.push_back(*d.payload);
      wout_[slot(p)][i] = members_[i].agent->step(t, inbox);
      fly(i, t);
      record(i, slot(p) + 1);
      at_[i] = p + 1;
    }
  }
  /// Advances drone i until its state is within `tolerance_m` of `goal` or period `to`; returns
  /// the period at whose start it first was (nullopt: not by `to`).
  std::optional<std::int64_t> advanceUntilAt(std::size_t i, const Vec3& goal, double tolerance_m,
                                             std::int64_t to) {
    for (;;) {
      if ((wpos_[slot(at_[i])][i] - goal).norm() <= tolerance_m) return at_[i];
      if (at_[i] >= to) return std::nullopt;
      advance(i, at_[i] + 1);
    }
  }
  [[nodiscard]] const std::vector<Vec3>& windowPositions(std::int64_t k) const {
    return wpos_[slot(k)];
  }
  [[nodiscard]] const std::vector<Vec3>& windowVelocities(std::int64_t k) const {
    return wvel_[slot(k)];
  }
  [[nodiscard]] const std::vector<double>& windowClearance(std::int64_t k) const {
    return wclear_[slot(k)];
  }
  /// Period k's messages into the network and the recorder, in drone order, as the sequential
  /// loop sends them (the radio range from the states at k).
  void publishWindow(std::int64_t k) {
    const double t = static_cast<double>(k) * h_;
    if (network_.limitedRange()) network_.setPositions(wpos_[slot(k)]);
    for (std::size_t i = 0; i < n_; ++i) {
      publish(i, t, wout_[slot(k)][i]);
      if (recorder_ != nullptr) recorder_->onStepped(i, t);
    }
  }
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

  [[nodiscard]] std::size_t slot(std::int64_t k) const { return static_cast<std::size_t>(k - k0_); }
  void record(std::size_t i, std::size_t slot) {
    wpos_[slot][i] = vehicles_[i].state().position;
    wvel_[slot][i] = vehicles_[i].state().velocity;
    if (!clearance_.empty()) wclear_[slot][i] = clearance_[i];
  }
  /// sense() for one drone.
  void senseOne(std::size_t i, double t) {
    OnboardSensor* sensor = members_[i].sensor.get();
    if (sensor == nullptr ||
        t + 0.5 * h_ < static_cast<double>(frames_[i] + 1) * sensor->periodS()) {
      return;
    }
    sensor->sense(t, vehicles_[i].state());
    ++frames_[i];
    if (const auto unsafe = sensor->firstUnsafeTime(members_[i].agent->committed(), t)) {
      members_[i].agent->onTrajectoryUnsafe(t, *unsafe);
    }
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
  // Windows: states at each period of the window ([slot][drone]), messages of each period, and
  // the period each drone is at.
  std::int64_t k0_ = 0;
  std::vector<std::vector<Vec3>> wpos_, wvel_;
  std::vector<std::vector<double>> wclear_;
  std::vector<std::vector<std::vector<traj::TrajectoryMsg>>> wout_;
  std::vector<std::int64_t> at_;
};

/// The run in windows of `window` periods; returns the period it stopped at (as the sequential
/// loop: all drones home, or max_steps).
std::int64_t runWindows(RunLoop& loop, analysis::MetricsAccumulator& metrics,
                        SwarmRecorder* recorder, const std::function<void(double)>& progress,
                        std::int64_t window, std::int64_t max_steps, std::int64_t log_every,
                        const std::vector<Vec3>& goals, double goal_tolerance_m,
                        double control_rate_hz) {
  const std::size_t n = loop.size();
  const double h = 1.0 / control_rate_hz;
  analysis::StateSample sample;
  std::vector<std::size_t> away;  // drones not home before the window
  std::vector<std::optional<std::int64_t>> home(n);
  for (std::int64_t k = 0;;) {
    const std::int64_t k0 = k;
    const std::int64_t k_end = std::min(k0 + window, max_steps);
    loop.beginWindow(k0, k_end - k0);
    // Which period ends the run, if one in the window does: the one at which the last drone not
    // yet home is home (the metrics' test on the same states). Those drones run first, each
    // until it is home; then every drone runs to the end found.
    away.clear();
    for (std::size_t i = 0; i < n; ++i) {
      if (!metrics.current().agents[i].reached_goal) away.push_back(i);
    }
    loop.pool().parallelFor(away.size(), [&](std::size_t j) {
      const std::size_t i = away[j];
      home[i] = loop.advanceUntilAt(i, goals[i], goal_tolerance_m, k_end);
    });
    std::int64_t k_last = k0;
    bool all_home = true;
    for (const std::size_t i : away) {
      if (!home[i]) all_home = false;
      if (home[i]) k_last = std::max(k_last, *home[i]);
    }
    if (!all_home) k_last = k_end;
    loop.pool().parallelFor(n, [&](std::size_t i) { loop.advance(i, k_last); });
    // The periods in order, as the sequential loop sees them.
    for (k = k0;; ++k) {
      const double t = static_cast<double>(k) * h;
      sample.t_s = t;
      sample.positions = loop.windowPositions(k);
      sample.velocities = loop.windowVelocities(k);
      if (k == k_last && !all_home && k_last < max_steps) break;  // the next window starts here
      metrics.add(t, sample.positions, sample.velocities, loop.windowClearance(k));
      if (recorder != nullptr && k % log_every == 0) recorder->onState(sample);
      const bool stop = metrics.current().allReachedGoal() || k >= max_steps;
      SP_CHECK(stop == (k == k_last), "window replay: stop at {} but the window ends at {}", k,
               k_last);
      if (stop) {
        if (recorder != nullptr && k % log_every != 0) recorder->onState(sample);
        return k;
      }
      if (progress && k % static_cast<std::int64_t>(control_rate_hz) == 0) progress(t);
      loop.publishWindow(k);
    }
  }
}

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
  // Windows of periods: with every link delayed by at least d_min, nothing sent in a period is
  // due within the next `window` ones, so each drone runs them alone (docs/design.md, "Parallel
  // simulation"): whole drones in parallel, then the periods replayed in order.
  const double d_min = network_.minPossibleDelayS();
  const auto window =
      options_.window_periods && d_min > 0.0
          ? static_cast<std::int64_t>(std::floor(d_min / h - 1e-6))
          : std::int64_t{0};
  if (window >= 2) {
    k = runWindows(loop, metrics, recorder, progress, window, max_steps, log_every, goals,
                   options_.metrics.goal_tolerance_m, options_.control_rate_hz);
  } else {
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
