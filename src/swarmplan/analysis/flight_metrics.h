// Flight metrics with RMADER's definitions (docs/design.md, "Outputs as evidence"), computed from
// sampled states. The same accumulator runs online at the integration rate inside the simulator and
// offline over a run's states.csv, so every summary can be recomputed from the states it was
// written with.
#pragma once

#include <limits>
#include <vector>

#include "swarmplan/common/spatial_grid.h"
#include "swarmplan/common/types.h"
#include "swarmplan/map/obstacles.h"

namespace swarmplan::analysis {

struct MetricsOptions {
  double goal_tolerance_m = 0.3;  ///< reached when the centre is this close to the goal
  double stop_speed_mps = 0.01;   ///< a stop: speed falls below this ...
  double moving_speed_mps = 0.2;  ///< ... after having exceeded this since the last stop
};

struct AgentMetrics {
  int id = 0;
  bool reached_goal = false;
  double travel_time_s = 0.0;  ///< first time within goal tolerance (the time limit if never)
  int stops = 0;               ///< stops before the final one (RMADER's definition)
  double path_length_m = 0.0;
  double max_speed_mps = 0.0;
  double min_obstacle_clearance_m = std::numeric_limits<double>::infinity();  ///< centre to surface
  bool obstacle_collision = false;  ///< body (radius) intersected an obstacle
};

struct SwarmMetrics {
  std::vector<AgentMetrics> agents;
  double min_inter_agent_distance_m =
      std::numeric_limits<double>::infinity();  ///< centre to centre
  int collision_pairs = 0;  ///< agent pairs that came closer than the sum of their radii
  double first_collision_time_s = -1.0;
  double duration_s = 0.0;
  [[nodiscard]] bool collisionFree() const { return collision_pairs == 0; }
  [[nodiscard]] bool obstacleCollisionFree() const;
  [[nodiscard]] bool allReachedGoal() const;
  [[nodiscard]] double meanTravelTime() const;
  [[nodiscard]] double meanStops() const;
};

class MetricsAccumulator {
 public:
  MetricsAccumulator(std::vector<Vec3> goals, std::vector<double> radii_m,
                     const std::vector<map::Obstacle>* obstacles, MetricsOptions options);

  /// One synchronous sample of every agent (same order as the goals). Times must increase.
  void add(double t_s, const std::vector<Vec3>& positions, const std::vector<Vec3>& velocities);
  /// add() with each agent's signed obstacle distance already computed by the caller
  /// (obstacle_distance_m[i] = map::signedDistance(obstacles, positions[i]); read only when there
  /// are obstacles): the same result. The simulator computes them on its threads.
  void add(double t_s, const std::vector<Vec3>& positions, const std::vector<Vec3>& velocities,
           const std::vector<double>& obstacle_distance_m);
  /// True when add() measures obstacle distances (obstacles were given and there are some).
  [[nodiscard]] bool measuresObstacles() const {
    return obstacles_ != nullptr && !obstacles_->empty();
  }
  [[nodiscard]] SwarmMetrics result() const;
  /// The metrics so far, without a copy.
  [[nodiscard]] const SwarmMetrics& current() const { return m_; }

 private:
  struct Track {
    bool has_prev = false;
    Vec3 prev = Vec3::Zero();
    bool armed = false;    // exceeded moving speed since the last stop
    int pending_stop = 0;  // a stop not yet known to be the final one
  };
  std::vector<Vec3> goals_;
  std::vector<double> radii_;
  const std::vector<map::Obstacle>* obstacles_;
  MetricsOptions options_;
  SwarmMetrics m_;
  /// The pairs of one sample: all of them with few drones, through grid_ with many.
  void pairs(double t_s, const std::vector<Vec3>& positions);
  void pair(double t_s, const std::vector<Vec3>& positions, std::size_t i, std::size_t j);
  static constexpr std::size_t kGridDrones = 48;
  std::vector<Track> tracks_;
  std::vector<char> collided_pair_;
  double max_radii_sum_ = 0.0;
  PointGrid grid_;
};

}  // namespace swarmplan::analysis
