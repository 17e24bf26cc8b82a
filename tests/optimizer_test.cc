#include "swarmplan/optim/bspline_optimizer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "analytic_fields.h"
#include "swarmplan/common/check.h"
#include "swarmplan/optim/trajectory_checks.h"

namespace swarmplan::optim {
namespace {

using testing::SpheresField;
using traj::KinematicState;
using traj::PeerTrajectory;
using traj::UniformBspline;

UniformBspline straightLine(const Vec3& from, const Vec3& to, double t0, double speed) {
  traj::PathFitOptions fit;
  fit.nominal_speed_mps = speed;
  return traj::pathToBspline({from, to}, KinematicState{from, Vec3::Zero(), Vec3::Zero()}, t0, fit);
}

TEST(BsplineOptimizer, AvoidsSphereWithinLimitsAndReachesGoal) {
  // The straight initial path crosses the sphere 0.15 m off its centre (a path exactly through
  // the centre has a gradient parallel to it, which no local method can resolve).
  const SpheresField field({{Vec3(4.0, 0.15, 1.0), 1.0}});
  const Vec3 start(0, 0, 1), goal(8, 0, 1);
  const UniformBspline initial = straightLine(start, goal, 0.0, 1.5);
  ASSERT_LT(checkClearance(initial, field, 0.0).min_clearance_m, 0.0);  // starts in collision

  OptimizerOptions opt;
  opt.cost.safe_distance_m = 0.5;
  opt.cost.v_max_mps = 2.0;
  opt.cost.a_max_mps2 = 2.0;
  // A light feasibility weight (the flown default is 50): this unit test pins the obstacle term's
  // pull against the limits; time reallocation then restores the limits.
  opt.cost.lambda_feasibility = 1.0;
  const OptimizeResult r = BsplineOptimizer(opt).optimize(initial, &field, {}, goal);
  EXPECT_TRUE(r.usable()) << toString(r.status) << ": " << r.reason << " evals " << r.evaluations
                          << " solves " << r.solves;
  EXPECT_GT(r.evaluations, 0);
  // +1 per solve for the gradient-scaling evaluation; NLopt may overrun maxeval within a line
  // search by a few evaluations.
  EXPECT_LE(r.evaluations, r.solves * (opt.max_evaluations + 15));
  EXPECT_LT(r.cost.total, r.initial_cost);
  const ClearanceReport c = checkClearance(r.spline, field, opt.cost.safe_distance_m - 0.05);
  EXPECT_TRUE(c.ok) << "min clearance " << c.min_clearance_m << " at t " << c.time_s;
  const LimitsReport lim = checkLimits(r.spline, 2.0, 2.0, 0.05, 0.005);
  EXPECT_TRUE(lim.ok) << lim.max_velocity_mps << " " << lim.max_acceleration_mps2;
  EXPECT_LT((r.spline.position(r.spline.endTime()) - goal).norm(), 0.15);
  // Start state untouched (first 3 control points fixed).
  EXPECT_NEAR((r.spline.position(0.0) - start).norm(), 0.0, 1e-9);
  EXPECT_NEAR(r.spline.velocity(0.0).norm(), 0.0, 1e-9);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(r.spline.controlPoint(i), initial.controlPoint(i));
  }
}

TEST(BsplineOptimizer, HeadOnPeerIsAvoidedInEllipsoidalDistance) {
  // Peer flies the opposite way at the same time, 0.1 m to the side.
  const Vec3 start(0, 0, 1), goal(8, 0, 1);
  const UniformBspline initial = straightLine(start, goal, 100.0, 1.5);
  const std::vector<PeerTrajectory> peers{
      {straightLine(Vec3(8, 0.1, 1), Vec3(0, 0.1, 1), 100.0, 1.5), 0.2, 2}};
  OptimizerOptions opt;
  opt.cost.own_radius_m = 0.2;
  opt.cost.swarm_margin_m = 0.6;  // C = 1.0 m
  const auto before = checkSeparation(initial, peers, 0.2, 0.6, 0.0, opt.cost.ellipsoid_c);
  ASSERT_LT(before.min_margin_m, -0.8);  // nearly head-on collision
  const OptimizeResult r = BsplineOptimizer(opt).optimize(initial, nullptr, peers, goal);
  EXPECT_TRUE(r.usable()) << toString(r.status) << ": " << r.reason << " evals " << r.evaluations
                          << " solves " << r.solves;
  EXPECT_GT(r.evaluations, 0);
  const auto after =
      checkSeparation(r.spline, peers, 0.2, 0.6, 0.0, opt.cost.ellipsoid_c, 0.05, 0.005);
  EXPECT_TRUE(after.ok) << "min margin " << after.min_margin_m << " at t " << after.time_s
                        << ", distance " << after.min_distance_m;
  EXPECT_TRUE(checkLimits(r.spline, 2.0, 2.0).ok);
  EXPECT_LT((r.spline.position(r.spline.endTime()) - goal).norm(), 0.15);
}

TEST(BsplineOptimizer, TimeReallocationFixesTooFastInitialGuess) {
  const Vec3 start(0, 0, 1), goal(12, 0, 1);
  traj::PathFitOptions fit;
  fit.nominal_speed_mps = 4.0;  // twice v_max
  fit.nominal_acceleration_mps2 = 4.0;
  const UniformBspline initial = traj::pathToBspline(
      {start, goal}, KinematicState{start, Vec3::Zero(), Vec3::Zero()}, 0.0, fit);
  OptimizerOptions opt;
  opt.cost.v_max_mps = 2.0;
  opt.cost.a_max_mps2 = 2.0;
  opt.cost.lambda_feasibility = 0.0;  // only time reallocation can fix it
  const OptimizeResult r = BsplineOptimizer(opt).optimize(initial, nullptr, {}, goal);
  EXPECT_TRUE(r.usable()) << toString(r.status) << ": " << r.reason << " evals " << r.evaluations
                          << " solves " << r.solves;
  EXPECT_GE(r.time_reallocations, 1);
  EXPECT_GT(r.time_stretch, 1.5);
  EXPECT_EQ(r.solves, r.time_reallocations + 1);
  EXPECT_GT(r.spline.knotSpan(), initial.knotSpan() * 1.5);
  EXPECT_NE(r.reason.find("reallocation"), std::string::npos)
      << r.reason << " evals " << r.evaluations << " solves " << r.solves;
  EXPECT_TRUE(checkLimits(r.spline, 2.0, 2.0).ok);
}

TEST(BsplineOptimizer, ReportsInfeasibleWhenStartStateViolatesLimits) {
  // Starting at 4 m/s with v_max 2: no time reallocation can change the start velocity.
  traj::PathFitOptions fit;
  fit.nominal_speed_mps = 2.0;
  const UniformBspline initial =
      traj::pathToBspline({Vec3(0, 0, 1), Vec3(8, 0, 1)},
                          KinematicState{Vec3(0, 0, 1), Vec3(4, 0, 0), Vec3::Zero()}, 0.0, fit);
  OptimizerOptions opt;
  opt.max_time_reallocations = 2;
  const OptimizeResult r = BsplineOptimizer(opt).optimize(initial, nullptr, {}, Vec3(8, 0, 1));
  EXPECT_EQ(r.status, OptimizeStatus::kInfeasible)
      << r.reason << " evals " << r.evaluations << " solves " << r.solves;
  EXPECT_FALSE(r.usable());
  EXPECT_EQ(r.time_reallocations, 2);
  EXPECT_NE(r.reason.find("limits violated"), std::string::npos)
      << r.reason << " evals " << r.evaluations << " solves " << r.solves;
}

TEST(BsplineOptimizer, MaxEvaluationsReported) {
  const SpheresField field({{Vec3(4.0, 0.15, 1.0), 1.0}});
  OptimizerOptions opt;
  opt.max_evaluations = 3;
  opt.max_time_reallocations = 0;
  opt.cost.v_max_mps = 100.0;  // keep the limits out of the way
  opt.cost.a_max_mps2 = 100.0;
  const UniformBspline initial = straightLine(Vec3(0, 0, 1), Vec3(8, 0, 1), 0.0, 1.5);
  const OptimizeResult r = BsplineOptimizer(opt).optimize(initial, &field, {}, Vec3(8, 0, 1));
  EXPECT_EQ(r.status, OptimizeStatus::kMaxIterations)
      << r.reason << " evals " << r.evaluations << " solves " << r.solves;
  // NLopt checks maxeval once per iteration, so a line search may overrun it a little.
  EXPECT_GE(r.evaluations, 3);
  EXPECT_LE(r.evaluations, 15);
}

/// A field that returns NaN: the optimizer must report divergence, not throw.
class NanField : public map::DistanceField {
 public:
  [[nodiscard]] double distance(const Vec3&) const override {
    return std::numeric_limits<double>::quiet_NaN();
  }
  double distanceAndGradient(const Vec3&, Vec3* g) const override {
    *g = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
    return std::numeric_limits<double>::quiet_NaN();
  }
};

TEST(BsplineOptimizer, NonFiniteCostIsDivergedNotThrown) {
  const NanField field;
  const UniformBspline initial = straightLine(Vec3(0, 0, 1), Vec3(3, 0, 1), 0.0, 1.0);
  OptimizeResult r;
  EXPECT_NO_THROW(r = BsplineOptimizer().optimize(initial, &field, {}, Vec3(3, 0, 1)));
  EXPECT_EQ(r.status, OptimizeStatus::kDiverged)
      << r.reason << " evals " << r.evaluations << " solves " << r.solves;
  EXPECT_EQ(r.spline.controlPoints(), initial.controlPoints());
}

TEST(BsplineOptimizer, MisuseThrows) {
  const UniformBspline quad(Eigen::Matrix3Xd::Zero(3, 6), 0.0, 0.1, 2);
  EXPECT_THROW((void)BsplineOptimizer().optimize(quad, nullptr, {}, Vec3::Zero()), UsageError);
  OptimizerOptions bad;
  bad.max_evaluations = 0;
  EXPECT_THROW(BsplineOptimizer{bad}, UsageError);
}

TEST(TrajectoryChecks, ClearanceAndSeparationOnKnownGeometry) {
  const SpheresField field({{Vec3(0, 2, 0), 1.0}});
  const UniformBspline line = straightLine(Vec3(-3, 0, 0), Vec3(3, 0, 0), 0.0, 1.0);
  const ClearanceReport c = checkClearance(line, field, 0.9, 0.001);
  EXPECT_NEAR(c.min_clearance_m, 1.0, 1e-3);
  EXPECT_TRUE(c.ok);
  EXPECT_FALSE(checkClearance(line, field, 1.1).ok);
  // Peer hovering 0.8 m above the middle of the line: ellipsoidal distance 0.4, C = 1.
  Eigen::Matrix3Xd q(3, 4);
  q.colwise() = Vec3(0, 0, 0.8);
  const std::vector<PeerTrajectory> peers{{UniformBspline(q, 0.0, 1.0), 0.2, 5}};
  const SeparationReport s = checkSeparation(line, peers, 0.2, 0.6, 0.0, 4.0, 0.0, 0.001);
  EXPECT_NEAR(s.min_margin_m, 0.4 - 1.0, 1e-3);
  EXPECT_NEAR(s.min_distance_m, 0.8, 1e-3);
  EXPECT_EQ(s.agent_id, 5);
  EXPECT_FALSE(s.ok);
}

TEST(TrajectoryChecks, RelaxedClearanceLetsADroneLeaveButNotGoDeeper) {
  EXPECT_DOUBLE_EQ(relaxedClearance(0.35, 0.25, 1.0), 0.35);  // start clear: the full clearance
  EXPECT_DOUBLE_EQ(relaxedClearance(0.35, 0.25, 0.35), 0.35);
  EXPECT_NEAR(relaxedClearance(0.35, 0.25, 0.30), 0.29, 1e-12);  // no closer than it is now
  EXPECT_DOUBLE_EQ(relaxedClearance(0.35, 0.25, 0.20), 0.25);    // never below the floor
  EXPECT_DOUBLE_EQ(relaxedClearance(0.25, 0.25, 0.10), 0.25);  // no relaxing when floor = required
}

}  // namespace
}  // namespace swarmplan::optim
