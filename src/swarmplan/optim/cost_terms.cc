#include "swarmplan/optim/cost_terms.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "swarmplan/common/check.h"
#include "swarmplan/traj/trajectory_distance.h"

namespace swarmplan::optim {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
using traj::kHullSlackM;
}  // namespace
namespace {

using traj::UniformBspline;

void checkGrad(const Eigen::Matrix3Xd& q, const Eigen::Matrix3Xd* grad) {
  SP_CHECK(grad == nullptr || grad->cols() == q.cols(), "gradient has {} columns, expected {}",
           grad ? grad->cols() : 0, q.cols());
}

/// Adds scale · g to the gradient of the control points that define the spline at local
/// parameter u of segment s (position weights).
void distribute(const UniformBspline& spline, int s, const UniformBspline::Weights& w,
                const Vec3& g, Eigen::Matrix3Xd* grad) {
  for (int j = 0; j <= spline.degree(); ++j) grad->col(s + j) += w[static_cast<size_t>(j)] * g;
}

}  // namespace

double smoothnessCost(const Eigen::Matrix3Xd& q, double scale, Eigen::Matrix3Xd* grad) {
  checkGrad(q, grad);
  double cost = 0.0;
  for (Eigen::Index i = 0; i + 3 < q.cols(); ++i) {
    const Vec3 jerk = q.col(i + 3) - 3.0 * q.col(i + 2) + 3.0 * q.col(i + 1) - q.col(i);
    cost += jerk.squaredNorm();
    if (grad != nullptr) {
      const Vec3 g = 2.0 * scale * jerk;
      grad->col(i + 3) += g;
      grad->col(i + 2) -= 3.0 * g;
      grad->col(i + 1) += 3.0 * g;
      grad->col(i) -= g;
    }
  }
  return cost;
}

double obstacleCost(const UniformBspline& spline, const map::DistanceField& field,
                    const CostOptions& options, double scale, Eigen::Matrix3Xd* grad) {
  const Eigen::Matrix3Xd& q = spline.controlPoints();
  checkGrad(q, grad);
  const double d_safe = options.safe_distance_m;
  double cost = 0.0;
  Vec3 dgrad;
  for (Eigen::Index i = 0; i < q.cols(); ++i) {
    const double d = field.distanceAndGradient(q.col(i), &dgrad);
    const double e = d_safe - d;
    if (e <= 0.0) continue;
    cost += e * e;
    if (grad != nullptr) grad->col(i) -= 2.0 * scale * e * dgrad;
  }
  const int samples = options.obstacle_samples_per_segment;
  if (samples > 0) {
    UniformBspline::Weights w;
    for (int s = 0; s < spline.numSegments(); ++s) {
      for (int k = 1; k <= samples; ++k) {
        const double u = static_cast<double>(k) / (samples + 1);
        spline.basisWeights(u, 0, &w);
        Vec3 p = Vec3::Zero();
        for (int j = 0; j <= spline.degree(); ++j) p += w[static_cast<size_t>(j)] * q.col(s + j);
        const double d = field.distanceAndGradient(p, &dgrad);
        const double e = d_safe - d;
        if (e <= 0.0) continue;
        cost += e * e;
        if (grad != nullptr) distribute(spline, s, w, -2.0 * scale * e * dgrad, grad);
      }
    }
  }
  return cost;
}

double feasibilityCost(const Eigen::Matrix3Xd& q, double dt_s, const CostOptions& options,
                       double scale, Eigen::Matrix3Xd* grad) {
  checkGrad(q, grad);
  SP_CHECK(dt_s > 0.0, "dt_s = {} must be positive", dt_s);
  const double inv_dt = 1.0 / dt_s;
  const double inv_dt2 = inv_dt * inv_dt;
  double cost = 0.0;
  for (Eigen::Index i = 0; i + 1 < q.cols(); ++i) {
    const Vec3 v = (q.col(i + 1) - q.col(i)) * inv_dt;
    const double norm = v.norm();
    const double e = norm - options.v_max_mps;
    if (e <= 0.0) continue;
    cost += e * e;
    if (grad != nullptr) {
      // d(e^2)/dv = 2 e v/||v||; dv/dq_{i+1} = 1/dt, dv/dq_i = -1/dt.
      const Vec3 g = (scale * 2.0 * e * inv_dt / norm) * v;
      grad->col(i + 1) += g;
      grad->col(i) -= g;
    }
  }
  for (Eigen::Index i = 0; i + 2 < q.cols(); ++i) {
    const Vec3 a = (q.col(i + 2) - 2.0 * q.col(i + 1) + q.col(i)) * inv_dt2;
    const double norm = a.norm();
    const double e = norm - options.a_max_mps2;
    if (e <= 0.0) continue;
    cost += e * e;
    if (grad != nullptr) {
      const Vec3 g = (scale * 2.0 * e * inv_dt2 / norm) * a;
      grad->col(i + 2) += g;
      grad->col(i + 1) -= 2.0 * g;
      grad->col(i) += g;
    }
  }
  return cost;
}

bool SwarmSamples::matches(const UniformBspline& spline) const {
  return t0_s == spline.startTime() && dt_s == spline.knotSpan() &&
         num_control_points == spline.numControlPoints();
}

double relaxedSwarmClearance(const CostOptions& options, double peer_radius_m, double e_start_m,
                             double e_goal_m) {
  const double c = options.swarmClearance(peer_radius_m);
  const double touching = options.own_radius_m + peer_radius_m;
  const double hard = touching + options.swarm_hard_margin_m;
  const double eps = options.swarm_relax_epsilon_m;
  const double relaxed = std::min({c, e_start_m - eps, std::max(hard, e_goal_m - eps)});
  return std::max(touching, relaxed);
}

SwarmSamples prepareSwarmSamples(const UniformBspline& spline,
                                 std::span<const traj::PeerTrajectory> peers,
                                 const CostOptions& options, const SwarmAnchors* anchors) {
  const int per_segment = options.swarm_samples_per_segment;
  SP_CHECK(per_segment >= 1, "swarm_samples_per_segment = {} must be >= 1", per_segment);
  SwarmSamples out;
  out.t0_s = spline.startTime();
  out.dt_s = spline.knotSpan();
  out.num_control_points = spline.numControlPoints();
  out.h_s = spline.knotSpan() / per_segment;
  out.num_peers = static_cast<int>(peers.size());
  const int num_samples = spline.numSegments() * per_segment + 1;
  out.segment.resize(static_cast<size_t>(num_samples));
  out.weights.resize(static_cast<size_t>(num_samples));
  out.peer_positions.resize(static_cast<size_t>(num_samples) * peers.size());
  const double ez = 1.0 / std::sqrt(options.ellipsoid_c);
  auto ellipsoidal = [ez](const Vec3& d) { return Vec3(d.x(), d.y(), ez * d.z()).norm(); };
  for (const traj::PeerTrajectory& peer : peers) {
    if (anchors == nullptr || !options.swarm_relax) {
      out.clearance_m.push_back(options.swarmClearance(peer.radius_m));
      continue;
    }
    const Vec3 peer_start = peer.traj.position(out.t0_s);
    const Vec3 peer_end = peer.traj.position(peer.traj.endTime());
    const double e_start = ellipsoidal(peer_start - anchors->start);
    // Only a peer resting for the whole plan (parked, or stopped) relaxes C_k at the goal.
    const bool resting = (peer_end - peer_start).norm() < 1e-3;
    const double e_goal = resting ? ellipsoidal(peer_end - anchors->goal) : kInf;
    out.clearance_m.push_back(relaxedSwarmClearance(options, peer.radius_m, e_start, e_goal));
  }
  const Vec3 scale_e(1.0, 1.0, ez);  // E^{1/2}
  for (int j = 0; j < num_samples; ++j) {
    const double t = out.t0_s + j * out.h_s;
    double u = 0.0;
    const auto js = static_cast<size_t>(j);
    out.segment[js] = spline.locate(t, &u);
    spline.basisWeights(u, 0, &out.weights[js]);
    const bool new_run = j == 0 || out.segment[js] != out.segment[js - 1];
    if (new_run) {
      out.run_begin.push_back(j);
      out.peer_box_lo.resize(out.peer_box_lo.size() + peers.size(), Vec3::Constant(kInf));
      out.peer_box_hi.resize(out.peer_box_hi.size() + peers.size(), Vec3::Constant(-kInf));
    }
    const size_t box0 = out.peer_box_lo.size() - peers.size();
    for (size_t k = 0; k < peers.size(); ++k) {
      const Vec3 pk = peers[k].traj.position(t);
      out.peer_positions[js * peers.size() + k] = pk;
      const Vec3 e = pk.cwiseProduct(scale_e);
      out.peer_box_lo[box0 + k] = out.peer_box_lo[box0 + k].cwiseMin(e);
      out.peer_box_hi[box0 + k] = out.peer_box_hi[box0 + k].cwiseMax(e);
    }
  }
  out.run_begin.push_back(num_samples);
  return out;
}

namespace {

/// max_i ||E^{1/2}(q_i - q_ref_i)||; +infinity when the counts differ.
double scaledDisplacement(const Eigen::Matrix3Xd& q, const Eigen::Matrix3Xd& q_ref,
                          const Vec3& scale_e) {
  if (q.cols() != q_ref.cols()) return kInf;
  double worst2 = 0.0;
  for (Eigen::Index i = 0; i < q.cols(); ++i) {
    worst2 = std::max(worst2, (q.col(i) - q_ref.col(i)).cwiseProduct(scale_e).squaredNorm());
  }
  return std::sqrt(worst2);
}

/// Rebuilds `c` at q: run r keeps the peers whose box of samples is within C_k + margin of the
/// box of the run's own segment's control points (both E^{1/2}-scaled).
void buildCandidates(const Eigen::Matrix3Xd& q, int degree, const SwarmSamples& samples,
                     const Vec3& scale_e, SwarmCandidates* c) {
  const auto num_peers = static_cast<size_t>(samples.num_peers);
  const size_t num_runs = samples.run_begin.size() - 1;
  c->q_ref = q;
  c->run_begin.clear();
  c->peers.clear();
  ++c->rebuilds;
  for (size_t r = 0; r < num_runs; ++r) {
    c->run_begin.push_back(static_cast<int>(c->peers.size()));
    const int seg = samples.segment[static_cast<size_t>(samples.run_begin[r])];
    const auto hull = q.middleCols(seg, degree + 1);
    const Vec3 own_lo = hull.rowwise().minCoeff().cwiseProduct(scale_e);
    const Vec3 own_hi = hull.rowwise().maxCoeff().cwiseProduct(scale_e);
    for (size_t k = 0; k < num_peers; ++k) {
      const double gap = traj::boxDistance(samples.peer_box_lo[r * num_peers + k],
                                           samples.peer_box_hi[r * num_peers + k], own_lo, own_hi);
      if (gap < samples.clearance_m[k] + c->margin_m + kHullSlackM) {
        c->peers.push_back(static_cast<int>(k));
      }
    }
  }
  c->run_begin.push_back(static_cast<int>(c->peers.size()));
}

}  // namespace

double swarmCost(const UniformBspline& spline, const SwarmSamples& samples,
                 const CostOptions& options, double scale, Eigen::Matrix3Xd* grad,
                 SwarmCandidates* candidates) {
  const Eigen::Matrix3Xd& q = spline.controlPoints();
  checkGrad(q, grad);
  SP_CHECK(samples.matches(spline), "swarm samples were prepared for another timing");
  SP_CHECK(options.ellipsoid_c > 0.0, "ellipsoid_c = {} must be positive", options.ellipsoid_c);
  if (samples.num_peers == 0) return 0.0;
  // E^{1/2} = diag(1, 1, 1/sqrt(c)).
  const double ez = 1.0 / std::sqrt(options.ellipsoid_c);
  const double h = samples.h_s;
  const auto num_peers = static_cast<size_t>(samples.num_peers);
  const Vec3 scale_e(1.0, 1.0, ez);
  // The pairs that can have cost: every own sample of a run lies in the hull of its segment's
  // control points, so the distance between the boxes bounds the E^{1/2} distance from below,
  // less how far the control points moved since the list was built (each sample is a convex
  // combination of them).
  SwarmCandidates local;
  local.margin_m = 0.0;
  SwarmCandidates& c = candidates != nullptr ? *candidates : local;
  if (candidates == nullptr || scaledDisplacement(q, c.q_ref, scale_e) > c.margin_m - kHullSlackM) {
    buildCandidates(q, spline.degree(), samples, scale_e, &c);
  }
  double cost = 0.0;
  const size_t num_runs = samples.run_begin.size() - 1;
  for (size_t r = 0; r < num_runs; ++r) {
    const auto pair_begin = static_cast<size_t>(c.run_begin[r]);
    const auto pair_end = static_cast<size_t>(c.run_begin[r + 1]);
    if (pair_begin == pair_end) continue;
    for (auto j = static_cast<size_t>(samples.run_begin[r]);
         j < static_cast<size_t>(samples.run_begin[r + 1]); ++j) {
      const int s = samples.segment[j];
      const UniformBspline::Weights& w = samples.weights[j];
      Vec3 p = Vec3::Zero();
      for (int m = 0; m <= spline.degree(); ++m) p += w[static_cast<size_t>(m)] * q.col(s + m);
      for (size_t i = pair_begin; i < pair_end; ++i) {  // the others have no cost here
        const auto k = static_cast<size_t>(c.peers[i]);
        const double clearance = samples.clearance_m[k];  // C
        const Vec3 diff = samples.peer_positions[j * num_peers + k] - p;
        const Vec3 r_e(diff.x(), diff.y(), ez * diff.z());  // E^{1/2}(p_k - p)
        const double norm2 = r_e.squaredNorm();
        if (norm2 >= clearance * clearance) continue;  // d >= 0: no cost, no sqrt
        const double norm = std::sqrt(norm2);
        const double d = norm - clearance;
        if (d >= 0.0) continue;
        cost += h * d * d;
        if (grad != nullptr && norm > 1e-12) {
          // ∂d/∂p = -E^{1/2} r / ||r||.
          const Vec3 dd_dp = -Vec3(r_e.x(), r_e.y(), ez * r_e.z()) / norm;
          distribute(spline, s, w, scale * h * 2.0 * d * dd_dp, grad);
        }
      }
    }
  }
  return cost;
}

double swarmCost(const UniformBspline& spline, std::span<const traj::PeerTrajectory> peers,
                 const CostOptions& options, double scale, Eigen::Matrix3Xd* grad) {
  checkGrad(spline.controlPoints(), grad);
  if (peers.empty()) return 0.0;
  return swarmCost(spline, prepareSwarmSamples(spline, peers, options), options, scale, grad);
}

double terminalCost(const UniformBspline& spline, const Vec3& goal, double scale,
                    Eigen::Matrix3Xd* grad) {
  const Eigen::Matrix3Xd& q = spline.controlPoints();
  checkGrad(q, grad);
  UniformBspline::Weights w;
  spline.basisWeights(1.0, 0, &w);
  const int s = spline.numSegments() - 1;
  Vec3 p = Vec3::Zero();
  for (int j = 0; j <= spline.degree(); ++j) p += w[static_cast<size_t>(j)] * q.col(s + j);
  const Vec3 e = p - goal;
  if (grad != nullptr) distribute(spline, s, w, 2.0 * scale * e, grad);
  return e.squaredNorm();
}

double boundsCost(const Eigen::Matrix3Xd& q, const CostOptions& options, double scale,
                  Eigen::Matrix3Xd* grad) {
  checkGrad(q, grad);
  if (!options.use_bounds) return 0.0;
  const Vec3 lo = options.bounds_min_m + Vec3::Constant(options.bounds_margin_m);
  const Vec3 hi = options.bounds_max_m - Vec3::Constant(options.bounds_margin_m);
  double cost = 0.0;
  for (Eigen::Index i = 0; i < q.cols(); ++i) {
    for (int a = 0; a < 3; ++a) {
      const double x = q(a, i);
      double e = 0.0;
      if (x < lo[a]) {
        e = x - lo[a];
      } else if (x > hi[a]) {
        e = x - hi[a];
      } else {
        continue;
      }
      cost += e * e;
      if (grad != nullptr) (*grad)(a, i) += 2.0 * scale * e;
    }
  }
  return cost;
}

}  // namespace swarmplan::optim
