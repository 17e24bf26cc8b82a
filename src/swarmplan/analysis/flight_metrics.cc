#include "swarmplan/analysis/flight_metrics.h"

#include <algorithm>
#include <cmath>

#include "swarmplan/common/check.h"

namespace swarmplan::analysis {

bool SwarmMetrics::obstacleCollisionFree() const {
  return std::none_of(agents.begin(), agents.end(),
                      [](const auto& a) { return a.obstacle_collision; });
}
bool SwarmMetrics::allReachedGoal() const {
  return !agents.empty() &&
         std::all_of(agents.begin(), agents.end(), [](const auto& a) { return a.reached_goal; });
}
double SwarmMetrics::meanTravelTime() const {
  double s = 0;
  for (const auto& a : agents) s += a.travel_time_s;
  return agents.empty() ? 0.0 : s / static_cast<double>(agents.size());
}
double SwarmMetrics::meanStops() const {
  double s = 0;
  for (const auto& a : agents) s += a.stops;
  return agents.empty() ? 0.0 : s / static_cast<double>(agents.size());
}

MetricsAccumulator::MetricsAccumulator(std::vector<Vec3> goals, std::vector<double> radii_m,
                                       const std::vector<map::Obstacle>* obstacles,
                                       MetricsOptions options)
    : goals_(std::move(goals)),
      radii_(std::move(radii_m)),
      obstacles_(obstacles),
      options_(options) {
  SP_CHECK(goals_.size() == radii_.size(), "{} goals but {} radii", goals_.size(), radii_.size());
  m_.agents.resize(goals_.size());
  for (std::size_t i = 0; i < goals_.size(); ++i) m_.agents[i].id = static_cast<int>(i);
  tracks_.resize(goals_.size());
  collided_pair_.assign(goals_.size() * goals_.size(), 0);
  for (std::size_t i = 0; i < radii_.size(); ++i) {
    for (std::size_t j = i + 1; j < radii_.size(); ++j) {
      max_radii_sum_ = std::max(max_radii_sum_, radii_[i] + radii_[j]);
    }
  }
}

void MetricsAccumulator::add(double t_s, const std::vector<Vec3>& positions,
                             const std::vector<Vec3>& velocities) {
  std::vector<double> distance;
  if (measuresObstacles()) {
    distance.reserve(positions.size());
    for (const Vec3& p : positions) distance.push_back(map::signedDistance(*obstacles_, p));
  }
  add(t_s, positions, velocities, distance);
}

void MetricsAccumulator::add(double t_s, const std::vector<Vec3>& positions,
                             const std::vector<Vec3>& velocities,
                             const std::vector<double>& obstacle_distance_m) {
  const std::size_t n = goals_.size();
  SP_CHECK(positions.size() == n && velocities.size() == n, "sample of {} / {} agents, expected {}",
           positions.size(), velocities.size(), n);
  SP_CHECK(!measuresObstacles() || obstacle_distance_m.size() == n,
           "{} obstacle distances for {} agents", obstacle_distance_m.size(), n);
  m_.duration_s = t_s;
  for (std::size_t i = 0; i < n; ++i) {
    AgentMetrics& a = m_.agents[i];
    Track& tr = tracks_[i];
    const Vec3& p = positions[i];
    if (tr.has_prev) a.path_length_m += (p - tr.prev).norm();
    tr.prev = p;
    tr.has_prev = true;
    const double speed = velocities[i].norm();
    a.max_speed_mps = std::max(a.max_speed_mps, speed);
    if (!a.reached_goal) {
      a.travel_time_s = t_s;
      if ((p - goals_[i]).norm() <= options_.goal_tolerance_m) a.reached_goal = true;
    }
    // Stops: speed below stop_speed after exceeding moving_speed. A stop is only counted once
    // the drone moves again before reaching its goal, so the final stop never counts.
    if (speed > options_.moving_speed_mps) {
      if (tr.pending_stop > 0 && !a.reached_goal) {
        a.stops += tr.pending_stop;
        tr.pending_stop = 0;
      }
      tr.armed = true;
    } else if (speed < options_.stop_speed_mps && tr.armed && !a.reached_goal) {
      tr.armed = false;
      tr.pending_stop = 1;
    }
    if (measuresObstacles()) {
      const double d = obstacle_distance_m[i];
      a.min_obstacle_clearance_m = std::min(a.min_obstacle_clearance_m, d);
      if (d < radii_[i]) a.obstacle_collision = true;
    }
  }
  pairs(t_s, positions);
}

void MetricsAccumulator::pair(double t_s, const std::vector<Vec3>& positions, std::size_t i,
                              std::size_t j) {
  const std::size_t n = goals_.size();
  const double d = (positions[i] - positions[j]).norm();
  m_.min_inter_agent_distance_m = std::min(m_.min_inter_agent_distance_m, d);
  if (d < radii_[i] + radii_[j] && collided_pair_[i * n + j] == 0) {
    collided_pair_[i * n + j] = 1;
    ++m_.collision_pairs;
    if (m_.first_collision_time_s < 0) m_.first_collision_time_s = t_s;
  }
}

void MetricsAccumulator::pairs(double t_s, const std::vector<Vec3>& positions) {
  const std::size_t n = goals_.size();
  // Only pairs closer than the smallest distance so far (which can lower it) or than their radii
  // sum (a collision) change the metrics: with many drones, a grid of cells that wide finds them
  // all without visiting every pair. The minimum of the same distances, in another order, is
  // the same number.
  const double reach = std::max(max_radii_sum_, m_.min_inter_agent_distance_m);
  if (n < kGridDrones || !std::isfinite(reach)) {
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) pair(t_s, positions, i, j);
    }
    return;
  }
  grid_.setCellM(reach);
  grid_.build(positions);
  for (std::size_t i = 0; i < n; ++i) {
    grid_.queryRadius(positions[i], reach, [&](int j) {
      if (static_cast<std::size_t>(j) > i) pair(t_s, positions, i, static_cast<std::size_t>(j));
    });
  }
}

SwarmMetrics MetricsAccumulator::result() const { return m_; }

}  // namespace swarmplan::analysis
