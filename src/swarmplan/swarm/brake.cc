#include "swarmplan/swarm/brake.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "swarmplan/common/check.h"
#include "swarmplan/common/polyline.h"
#include "swarmplan/traj/trajectory_distance.h"

namespace swarmplan::swarm {
namespace {

using traj::UniformBspline;

/// Length of b's path over [t0, t1], sampled every step_s.
double pathLength(const UniformBspline& b, double t0, double t1, double step_s = 0.02) {
  double len = 0.0;
  Vec3 prev = b.position(t0);
  const int n = std::max(1, static_cast<int>(std::ceil((t1 - t0) / step_s)));
  for (int k = 1; k <= n; ++k) {
    const Vec3 p = b.position(std::min(t1, t0 + k * step_s));
    len += (p - prev).norm();
    prev = p;
  }
  return len;
}

double widening(const PeerWidening& widen, int id) { return widen ? widen(id) : 0.0; }

}  // namespace

bool comesWithin(const UniformBspline& b, const Vec3& c, TimeS t_from, double r) {
  double u = 0.0;
  const int first = b.locate(t_from, &u);
  const Eigen::Matrix3Xd& q = b.controlPoints();
  for (int s = first; s < b.numSegments(); ++s) {
    const auto box = q.middleCols(s, b.degree() + 1);
    const Vec3 lo = box.rowwise().minCoeff(), hi = box.rowwise().maxCoeff();
    const Vec3 outside = (lo - c).cwiseMax(c - hi).cwiseMax(0.0);
    if (outside.squaredNorm() < r * r) return true;
  }
  return false;
}

HullBall hullBall(const UniformBspline& b, TimeS t_from) {
  double u = 0.0;
  const int first = b.locate(t_from, &u);
  const auto q = b.controlPoints().rightCols(b.numControlPoints() - first);
  HullBall ball{0.5 * (q.rowwise().minCoeff() + q.rowwise().maxCoeff()), 0.0};
  for (Eigen::Index i = 0; i < q.cols(); ++i) {
    ball.radius_m = std::max(ball.radius_m, (q.col(i) - ball.centre).norm());
  }
  return ball;
}

UniformBspline brakeTrajectory(const UniformBspline& committed, TimeS now, double decel_mps2,
                               int later_knots) {
  const UniformBspline& c = committed;
  const double dt = c.knotSpan();
  const double decel = decel_mps2;
  SP_CHECK(c.degree() == 3, "the brake assumes a cubic spline, not degree {}", c.degree());
  // The segment [t_m, t_m+1] holding `now` uses q_m..q_m+3; keep them (and later_knots more), so
  // the brake starts at knot j = m + 1 + later_knots and replaces q_j+3 on (q_j, q_j+1, q_j+2 fix
  // position, velocity and acceleration at t_j).
  const int m = std::max(0, static_cast<int>(std::floor((now - c.startTime()) / dt + 1e-9)));
  const int j = m + 1 + std::max(0, later_knots);
  std::vector<Vec3> old = c.controlPointVector();
  // A trajectory at rest sooner: rest points up to q_j+2, so knot j + 1 is covered.
  if (static_cast<int>(old.size()) < j + 3) old.resize(static_cast<std::size_t>(j + 3), old.back());
  std::vector<Vec3> q(old.begin(), old.begin() + j + 3);
  // The stop follows the old control polygon from q_j+2 on, so the new spline stays in the
  // convex hulls of points on the old polygon, close to the path the drone's map found clear up
  // to the unsafe point (a straight stop would leave it for space nobody checked). Past the
  // polygon's end it rests.
  const Path polygon(old.begin() + j + 2, old.end());
  ArcLengthCursor along(polygon);
  const double speed =
      (q[static_cast<std::size_t>(j + 2)] - q[static_cast<std::size_t>(j + 1)]).norm() / dt;
  double arc_m = 0.0;
  for (int k = 1;; ++k) {
    // Control-point speed falls by a_brake · dt per knot span (deceleration within a_brake on
    // the convex hull once the fixed points are passed).
    const double s = std::max(0.0, speed - decel * dt * k);
    arc_m += s * dt;
    q.push_back(along.at(arc_m));
    if (s <= 0.0) break;
  }
  q.push_back(q.back());  // the last three control points equal: at rest
  q.push_back(q.back());
  return UniformBspline(q, c.startTime(), dt, 3);
}

double peerClearance(const UniformBspline& b, const PeerStore& peers, TimeS now,
                     double separation_m, const PeerWidening& widen) {
  // Peers whose trajectories cannot come near b's hull from now on are skipped.
  const HullBall hull = hullBall(b, now);
  double best = std::numeric_limits<double>::infinity();
  for (const int id : peers.peerIds()) {
    const double widen_m = widening(widen, id);
    const double reach_m = hull.radius_m + separation_m + 0.1 + widen_m;
    for (const PeerEntry* e : peers.entries(id)) {
      if (!comesWithin(e->traj, hull.centre, now, reach_m)) continue;
      const double t_to = std::max({b.endTime(), e->traj.endTime(), now});
      best = std::min(best, traj::minDistance(b, e->traj, now, t_to) - widen_m);
    }
  }
  return best;
}

BrakeChoice chooseBrake(const UniformBspline& committed, const PeerStore& peers, TimeS now,
                        TimeS safe_until, const BrakeOptions& options, const PeerWidening& widen) {
  const double sep = options.separation_m;
  BrakeChoice best{brakeTrajectory(committed, now, options.decel_mps2), 0.0};
  best.clearance_m = peerClearance(best.trajectory, peers, now, sep, widen);
  const double enough_m = sep + 0.1;
  if (best.clearance_m < enough_m) {
    // Any stop whose path to rest is no longer than the committed trajectory's up to safe_until
    // ends where the drone's map found the way clear (all of them follow the same polygon).
    const double budget_m = pathLength(committed, now, std::max(now, safe_until));
    constexpr int kMaxLaterKnots = 20;
    for (const double decel : {options.decel_mps2, 0.5 * options.decel_mps2}) {
      for (int k = 0; k <= kMaxLaterKnots && best.clearance_m < enough_m; ++k) {
        if (k == 0 && decel == options.decel_mps2) continue;  // the plain brake
        UniformBspline c = brakeTrajectory(committed, now, decel, k);
        if (pathLength(c, now, c.restTime()) > budget_m) break;  // later starts only go further
        const double d = peerClearance(c, peers, now, sep, widen);
        if (d > best.clearance_m + 1e-6) {
          best.trajectory = std::move(c);
          best.clearance_m = d;
        }
      }
    }
  }
  return best;
}

std::optional<BrakeChoice> brakeForUnsafe(const UniformBspline& committed, const PeerStore& peers,
                                          TimeS now, TimeS t_unsafe, const BrakeOptions& options,
                                          const PeerWidening& widen) {
  const double rest_s = brakeTrajectory(committed, now, options.decel_mps2).restTime();
  if (t_unsafe - options.reaction_s > rest_s) return std::nullopt;  // a replan has time
  if (committed.restTime() <= rest_s + 1e-9) return std::nullopt;   // already stopping as fast
  return chooseBrake(committed, peers, now, t_unsafe - options.reaction_s, options, widen);
}

std::optional<TimeS> firstPeerCollision(const UniformBspline& committed, const PeerStore& peers,
                                        TimeS now, const BrakeOptions& options,
                                        const PeerWidening& widen) {
  const HullBall hull = hullBall(committed, now);
  std::optional<TimeS> t_hit;
  for (const int id : peers.peerIds()) {
    // The peer may be up to its widening from where its stamps put it (its clock's residual).
    const double widen_m = widening(widen, id);
    for (const PeerEntry* e : peers.entries(id)) {
      if (!e->msg.isCommitted()) continue;  // a `new` one may never be flown
      const double collide_m = options.radius_m + e->msg.radius_m + options.margin_m + widen_m;
      if (!comesWithin(e->traj, hull.centre, now, hull.radius_m + collide_m)) continue;
      const auto t = traj::firstConflictTime(committed, e->traj, now, collide_m);
      if (t && (!t_hit || *t < *t_hit)) t_hit = t;
    }
  }
  return t_hit;
}

std::optional<BrakeChoice> brakeForPeer(const UniformBspline& committed, const PeerStore& peers,
                                        TimeS now, TimeS t_hit, TimeS point_a,
                                        const BrakeOptions& options, const PeerWidening& widen) {
  // Brake once neither a replan started now (it would take over at its point A) nor the stop
  // itself (at rest by rest_s) can wait any longer.
  const double rest_s = brakeTrajectory(committed, now, options.decel_mps2).restTime();
  if (t_hit - options.reaction_s > std::max(point_a, rest_s)) return std::nullopt;  // not yet
  if (committed.restTime() <= rest_s + 1e-9) return std::nullopt;  // already stopping as fast
  BrakeChoice brake = chooseBrake(committed, peers, now, committed.restTime(), options, widen);
  const double flying_on_m = peerClearance(committed, peers, now, options.separation_m, widen);
  if (brake.clearance_m <= flying_on_m + 1e-6) return std::nullopt;  // no better than flying on
  return brake;
}

}  // namespace swarmplan::swarm
