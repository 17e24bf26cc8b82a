// Peers in range (docs/design.md, "10 to 1000 drones"): the PeerStore's range rule, the radio
// range of the simulated network, and the grids behind them. The attack: a peer flying straight
// at a drone from far away at full speed, with the largest delay the rule allows; it is left out
// while far, and must be stored again before its trajectory can come near anything the drone
// flies. A rule with too small a reach fails the same test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include "swarmplan/analysis/flight_metrics.h"
#include "swarmplan/comm/sim_network.h"
#include "swarmplan/common/spatial_grid.h"
#include "swarmplan/map/obstacles.h"
#include "swarmplan/sim/obstacle_index.h"
#include "swarmplan/swarm/agent.h"
#include "swarmplan/swarm/peer_store.h"
#include "swarmplan/traj/trajectory_distance.h"
#include "swarmplan/traj/uniform_bspline.h"

namespace swarmplan {
namespace {

using swarm::PeerStore;
using swarm::PeerStoreOptions;
using traj::TrajectoryMsg;
using traj::UniformBspline;

UniformBspline hover(const Vec3& p, double t0 = 0.0, double dt = 0.15) {
  return UniformBspline(std::vector<Vec3>(4, p), t0, dt);
}

TrajectoryMsg msgAt(int id, const Vec3& p, double now, std::uint64_t seq,
                    TrajectoryMsg::Kind kind = TrajectoryMsg::Kind::kCommitted) {
  return TrajectoryMsg::fromBspline(hover(p, now), id, seq, kind, now, 0.2);
}

PeerStoreOptions rangedOptions(double reach_m = 10.0) {
  PeerStoreOptions o;
  o.range.reach_m = reach_m;
  o.range.margin_m = 0.7;
  return o;
}

TEST(PeersInRange, FarMessageIsAcceptedButNotStored) {
  PeerStore store(0, rangedOptions());
  store.observeOwn(hover(Vec3(0, 0, 1)), 0.0);
  const auto far = store.accept(msgAt(1, Vec3(50, 0, 1), 0.0, 1), 0.0);
  EXPECT_TRUE(far.accepted());
  EXPECT_TRUE(far.out_of_range);
  EXPECT_TRUE(far.plausible);  // its latency is still measured
  EXPECT_TRUE(store.peerIds().empty());
  const auto near = store.accept(msgAt(2, Vec3(9, 0, 1), 0.0, 1), 0.0);
  EXPECT_TRUE(near.accepted());
  EXPECT_FALSE(near.out_of_range);
  EXPECT_EQ(store.peerIds(), std::vector<int>{2});
  EXPECT_EQ(store.outOfRangeMessages(), 1);
  EXPECT_TRUE(store.rangeRule());
}

TEST(PeersInRange, TheOwnCommittedBoxCountsAsReach) {
  // Reach 10 m around the position, but the committed trajectory runs 30 m east: a peer near
  // its far end is kept.
  PeerStore store(0, rangedOptions());
  const UniformBspline east({Vec3(0, 0, 1), Vec3(0, 0, 1), Vec3(0, 0, 1), Vec3(10, 0, 1),
                             Vec3(20, 0, 1), Vec3(30, 0, 1), Vec3(30, 0, 1), Vec3(30, 0, 1)},
                            0.0, 0.15);
  store.observeOwn(east, 0.0);
  EXPECT_FALSE(store.accept(msgAt(1, Vec3(30, 0.5, 1), 0.0, 1), 0.0).out_of_range);
  EXPECT_TRUE(store.accept(msgAt(2, Vec3(30, 12, 1), 0.0, 1), 0.0).out_of_range);
}

TEST(PeersInRange, AFarCommittedMessageReplacesWhatWasStored) {
  PeerStore store(0, rangedOptions());
  store.observeOwn(hover(Vec3(0, 0, 1)), 0.0);
  ASSERT_TRUE(store.accept(msgAt(1, Vec3(3, 0, 1), 0.0, 1), 0.0).accepted());
  ASSERT_TRUE(
      store.accept(msgAt(1, Vec3(4, 0, 1), 0.01, 2, TrajectoryMsg::Kind::kNew), 0.01).accepted());
  ASSERT_EQ(store.entries(1).size(), 2U);
  // A far `new` one replaces only the `new` entry; a far committed one both.
  EXPECT_TRUE(store.accept(msgAt(1, Vec3(60, 0, 1), 0.02, 3, TrajectoryMsg::Kind::kNew), 0.02)
                  .out_of_range);
  EXPECT_EQ(store.entries(1).size(), 1U);
  EXPECT_TRUE(store.accept(msgAt(1, Vec3(60, 0, 1), 0.03, 4), 0.03).out_of_range);
  EXPECT_TRUE(store.entries(1).empty());
  EXPECT_TRUE(store.peerIds().empty());
}

TEST(PeersInRange, OrderAndRateLimitStillApplyOutOfRange) {
  PeerStore store(0, rangedOptions());
  store.observeOwn(hover(Vec3(0, 0, 1)), 0.0);
  ASSERT_TRUE(store.accept(msgAt(1, Vec3(60, 0, 1), 1.0, 5), 1.0).accepted());
  // An older (stamp, seq) of the same sender is stale whether near or far.
  EXPECT_EQ(store.accept(msgAt(1, Vec3(60, 0, 1), 0.5, 4), 1.0).verdict,
            swarm::MessageVerdict::kStale);
  EXPECT_EQ(store.accept(msgAt(1, Vec3(1, 0, 1), 0.5, 4), 1.0).verdict,
            swarm::MessageVerdict::kStale);
  // Malformed stays malformed far away.
  TrajectoryMsg bad = msgAt(2, Vec3(60, 0, 1), 1.0, 1);
  bad.control_points.resize(2);
  EXPECT_EQ(store.accept(bad, 1.0).verdict, swarm::MessageVerdict::kMalformed);
}

TEST(PeersInRange, StoredEntriesArePrunedOnceOutOfRange) {
  PeerStore store(0, rangedOptions());
  store.observeOwn(hover(Vec3(0, 0, 1)), 0.0);
  ASSERT_TRUE(store.accept(msgAt(1, Vec3(5, 0, 1), 0.0, 1), 0.0).accepted());
  store.observeOwn(hover(Vec3(-40, 0, 1), 0.1), 0.1);  // within the prune period: kept
  EXPECT_EQ(store.peerIds(), std::vector<int>{1});
  store.observeOwn(hover(Vec3(-40, 0, 1), 0.3), 0.3);
  EXPECT_TRUE(store.peerIds().empty());
  EXPECT_EQ(store.prunedEntries(), 1);
}

TEST(PeersInRange, ABareStoreKeepsEverything) {
  PeerStore store(0, PeerStoreOptions{});  // no reach derived: the rule is off
  store.observeOwn(hover(Vec3(0, 0, 1)), 0.0);
  EXPECT_FALSE(store.rangeRule());
  EXPECT_FALSE(store.accept(msgAt(1, Vec3(500, 0, 1), 0.0, 1), 0.0).out_of_range);
  EXPECT_EQ(store.peerIds().size(), 1U);
}

TEST(PeersInRange, ReachAndRadioRangeFormulas) {
  const swarm::PeerReachInputs in;  // the scenario defaults: v_max 2, horizon 7, 0.5 s, 1 s
  EXPECT_NEAR(swarm::peerHearingGapS(in), 0.5 + 2.0 + 0.1, 1e-12);
  EXPECT_NEAR(swarm::peerReachM(in), 14.0 + 1.5 * 2.0 * (2.6 + 1.2), 1e-9);
  EXPECT_NEAR(swarm::ownExtentBoundM(in), 28.0 + 1.5 * 2.0 * 1.2 + 1.0, 1e-9);
  EXPECT_NEAR(swarm::minRadioRangeM(in, 0.9), 32.6 + 32.6 + 0.9 + 6.0 + 0.2, 1e-9);
  swarm::PeerReachInputs no_republish = in;
  no_republish.republish_period_s = 0.0;
  EXPECT_TRUE(std::isinf(swarm::peerReachM(no_republish)));
}

TEST(PeersInRange, BoxesApartImpliesNoConflict) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-6.0, 6.0);
  int apart = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<Vec3> qa, qb;
    for (int i = 0; i < 8; ++i) {
      qa.emplace_back(u(rng), u(rng), 1.0);
      qb.emplace_back(u(rng) + 8.0, u(rng), 1.0);
    }
    const UniformBspline a(qa, 0.0, 0.2), b(qb, 0.1, 0.2);
    for (const double sep : {0.5, 2.0, 4.0}) {
      if (swarm::boxesApart(a, b, 0.3, sep)) {
        ++apart;
        EXPECT_FALSE(traj::conflicts(a, b, 0.3, sep, 0.005));
      }
    }
  }
  EXPECT_GT(apart, 10);
}

// --- The attack: a peer at full speed from far away, the largest delay the rule allows ---

/// Straight to the local goal at `speed`, on the agent's knot span.
class LinePlanner final : public planner::TrajectoryPlanner {
 public:
  LinePlanner(double speed, double dt) : speed_(speed), dt_(dt) {}
  planner::PlanResult plan(const planner::PlanRequest& req) override {
    planner::PlanResult r;
    traj::PathFitOptions fit;
    fit.nominal_speed_mps = speed_;
    fit.knot_span_s = dt_;
    r.trajectory =
        traj::pathToBspline({req.start.pos_m, req.local_goal}, req.start, req.start_time_s, fit);
    r.status = planner::PlanStatus::kSuccess;
    return r;
  }

 private:
  double speed_, dt_;
};

struct AttackResult {
  std::int64_t left_out = 0;  // messages the receiver left out for being out of range
  int violations = 0;         // steps at which the peer could matter but was unknown
  double first_violation_gap_m = 0.0;
};

/// Drone 0 flies east from x = 0, drone 1 west from x = `gap`, 0.3 m apart in y, both at v_max
/// (2 m/s) with a horizon of 7 m, every message delayed by `delay_s` (the rule assumes at most
/// δ_DC's cap, 1 s). At every 10 ms step, the trajectory of drone 1 that a store keeping
/// everything would hold (the latest executed one delivered) *matters* when it comes within the
/// separation plus both radii of drone 0's committed trajectory, or of anything drone 0 may
/// commit next (its plan reach around its next point A, at most 1.2 s ahead). Then drone 0 must
/// hold it.
AttackResult attack(double gap, double delay_s, double reach_override_m) {
  swarm::AgentOptions o;
  o.v_max_mps = 2.0;
  o.horizon_m = 7.0;
  o.delay_check.mode = swarm::DelayMode::kCdd;
  o.delay_check.window_s = delay_s + 0.05;
  o.adaptive.enabled = true;  // cap 1 s: the rule's delay bound
  o.republish_period_s = 0.5;
  o.peers.range.reach_m = reach_override_m;  // 0: derived by the agent
  o.peer_brake = false;
  o.give_way.enabled = false;
  LinePlanner planner(2.0, o.knot_span_s);
  std::vector<swarm::AgentOptions> opts(2, o);
  opts[0].id = 0;
  opts[0].goal = Vec3(gap + 20.0, 0, 1);
  opts[1].id = 1;
  opts[1].goal = Vec3(-20.0, 0.3, 1);
  const auto compute = [](const planner::PlanResult&) { return 0.01; };
  swarm::Agent a0(opts[0], Vec3(0, 0, 1), 0.0, &planner, compute);
  swarm::Agent a1(opts[1], Vec3(gap, 0.3, 1), 0.0, &planner, compute);
  struct InFlight {
    double due;
    int to;
    TrajectoryMsg msg;
  };
  std::deque<InFlight> wire;
  std::optional<UniformBspline> delivered;  // what a full store holds of drone 1
  AttackResult res;
  const double h = 0.01;
  const double matter_m = o.separation_m + 2.0 * o.radius_m;
  for (int k = 0; k * h < gap / 4.0 + 3.0; ++k) {
    const double t = k * h;
    std::vector<TrajectoryMsg> in0, in1;
    while (!wire.empty() && wire.front().due <= t + 1e-9) {
      const InFlight& f = wire.front();
      if (f.to == 0) {
        if (f.msg.isCommitted()) delivered = f.msg.toBspline();
        in0.push_back(f.msg);
      } else {
        in1.push_back(f.msg);
      }
      wire.pop_front();
    }
    for (auto& m : a0.step(t, in0)) wire.push_back({t + delay_s, 1, m});
    for (auto& m : a1.step(t, in1)) wire.push_back({t + delay_s, 0, m});
    if (!delivered) continue;
    const UniformBspline& c0 = a0.committed();
    const bool near_committed = !swarm::boxesApart(c0, *delivered, t, matter_m);
    const UniformBspline next_a = hover(c0.position(t + 1.2), t);
    const bool near_plans = !swarm::boxesApart(next_a, *delivered, t, matter_m + 2.0 * o.horizon_m);
    if ((near_committed || near_plans) && a0.peers().entries(1).empty()) {
      if (res.violations == 0) {
        res.first_violation_gap_m = (c0.position(t) - a1.committed().position(t)).norm();
      }
      ++res.violations;
    }
  }
  res.left_out = a0.peers().outOfRangeMessages() + a0.peers().prunedEntries();
  return res;
}

TEST(PeersInRange, AFarPeerIsKnownAgainBeforeItCanMatter) {
  for (const double delay_s : {0.1, 0.5, 0.95}) {
    SCOPED_TRACE(delay_s);
    const AttackResult r = attack(120.0, delay_s, 0.0);
    EXPECT_GT(r.left_out, 0) << "the peer was never left out: the test exercises nothing";
    EXPECT_EQ(r.violations, 0) << "unknown while it mattered, first at " << r.first_violation_gap_m
                               << " m";
  }
}

TEST(PeersInRange, TooSmallAReachFailsTheAttack) {
  // The same flight with a reach of 3 m: the peer is still unknown when it matters.
  const AttackResult r = attack(120.0, 0.95, 3.0);
  EXPECT_GT(r.violations, 0);
}

// --- The radio range of the simulated network ---

TEST(PeersInRange, RadioRangeReachesOnlyNeighboursAndKeepsTheirStreams) {
  const comm::LinkModel jitter{.fixed_delay_s = 0.05, .jitter_s = 0.02,
                               .jitter_kind = comm::JitterKind::kUniform};
  comm::SimNetworkOptions ranged{.default_link = jitter, .seed = 5};
  ranged.range_m = 10.0;
  comm::SimNetwork<int> with(ranged), without({.default_link = jitter, .seed = 5});
  for (int i = 0; i < 3; ++i) {
    with.addAgent(i);
    without.addAgent(i);
  }
  const std::vector<Vec3> pos{Vec3(0, 0, 1), Vec3(8, 0, 1), Vec3(30, 0, 1)};
  with.setPositions(pos);
  for (int k = 0; k < 50; ++k) {
    EXPECT_EQ(with.send(0, k * 0.01, k), 1U);
    without.send(0, k * 0.01, k);
  }
  EXPECT_EQ(with.stats().out_of_range, 50U);
  const auto a = with.popDueFor(1, 1e9), b = without.popDueFor(1, 1e9);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].delivery_time_s, b[i].delivery_time_s);  // the same stream on link 0 -> 1
  }
  EXPECT_TRUE(with.popDueFor(2, 1e9).empty());
  EXPECT_FALSE(with.send(0, 2, 1.0, 99));  // unicast out of range: not sent
  with.setPositions(std::vector<Vec3>{Vec3(0, 0, 1), Vec3(8, 0, 1), Vec3(9, 0, 1)});
  EXPECT_EQ(with.send(0, 1.1, 7), 2U);
}

// --- The grids give the results of the full loops ---

TEST(PeersInRange, PointGridFindsEveryPointWithinTheRadius) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> x(-50.0, 50.0), y(-500.0, 500.0);
  std::vector<Vec3> pts;
  for (int i = 0; i < 800; ++i) pts.emplace_back(x(rng), y(rng), 1.0);
  PointGrid grid(7.5);
  grid.build(pts);
  for (int q = 0; q < 100; ++q) {
    const Vec3 c(x(rng), y(rng), 1.0);
    std::vector<int> got, want;
    grid.queryRadius(c, 7.5, [&](int id) {
      if ((pts[static_cast<std::size_t>(id)] - c).norm() <= 7.5) got.push_back(id);
    });
    for (int i = 0; i < static_cast<int>(pts.size()); ++i) {
      if ((pts[static_cast<std::size_t>(i)] - c).norm() <= 7.5) want.push_back(i);
    }
    std::sort(got.begin(), got.end());
    EXPECT_EQ(got, want);
  }
}

TEST(PeersInRange, ObstacleIndexEqualsTheFullMinimum) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> x(-20.0, 20.0), y(-150.0, 150.0), s(0.2, 1.2);
  std::vector<map::Obstacle> obstacles;
  for (int i = 0; i < 1500; ++i) {
    if (i % 3 == 0) {
      obstacles.emplace_back(map::Cylinder{Vec2(x(rng), y(rng)), 0.5 * s(rng), 0.0, 2.0});
    } else {
      const Vec3 lo(x(rng), y(rng), 0.0);
      obstacles.emplace_back(map::Box{lo, lo + Vec3(s(rng), s(rng), 2.0)});
    }
  }
  const sim::ObstacleIndex index(obstacles);
  std::uniform_real_distribution<double> far_x(-60.0, 60.0), far_y(-200.0, 200.0), z(-1.0, 4.0);
  for (int q = 0; q < 2000; ++q) {
    const Vec3 p(far_x(rng), far_y(rng), z(rng));
    EXPECT_EQ(index.signedDistance(p), map::signedDistance(obstacles, p)) << p.transpose();
  }
  EXPECT_TRUE(std::isinf(sim::ObstacleIndex({}).signedDistance(Vec3::Zero())));
}

TEST(PeersInRange, GridMetricsEqualTheAllPairsLoop) {
  // 120 drones random-walking in a strip: the accumulator (a grid from 48 drones on) against a
  // loop over every pair.
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> x(-20.0, 20.0), y(-180.0, 180.0), step(-0.3, 0.3);
  const std::size_t n = 120;
  std::vector<Vec3> pos(n), vel(n, Vec3::Zero()), goals(n, Vec3(1e3, 0, 0));
  for (auto& p : pos) p = Vec3(x(rng), y(rng), 1.0);
  analysis::MetricsAccumulator acc(goals, std::vector<double>(n, 0.2), nullptr, {});
  double min_d = std::numeric_limits<double>::infinity();
  std::vector<char> hit(n * n, 0);
  int pairs = 0;
  for (int k = 0; k < 200; ++k) {
    for (auto& p : pos) p += Vec3(step(rng), step(rng) * 10.0, 0.0);
    acc.add(k * 0.01, pos, vel);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        const double d = (pos[i] - pos[j]).norm();
        min_d = std::min(min_d, d);
        if (d < 0.4 && !hit[i * n + j]) {
          hit[i * n + j] = 1;
          ++pairs;
        }
      }
    }
    ASSERT_EQ(acc.current().min_inter_agent_distance_m, min_d) << "step " << k;
  }
  EXPECT_EQ(acc.current().collision_pairs, pairs);
  EXPECT_GT(pairs, 0);
}

}  // namespace
}  // namespace swarmplan
