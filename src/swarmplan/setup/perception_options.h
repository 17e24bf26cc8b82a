// The scenario's `perception` section turned into one drone's sensing options: camera, fusion
// and scan options, the heading reference and the initial yaw.
#pragma once

#include "swarmplan/config/scenario.h"
#include "swarmplan/perception/drone_perception.h"
#include "swarmplan/sim/heading_reference.h"

namespace swarmplan::setup {

/// Camera, fusion and scan options of drone `id`: the map inflation is the ground-truth map's
/// (vehicle.radius_m + planner.safety_margin_m) and the noise stream depends on the simulation
/// seed and the drone.
perception::DronePerceptionOptions dronePerceptionOptions(const config::Scenario& s, int id);

/// Heading reference options from perception.max_yaw_rate_dps and yaw_lookahead_s.
sim::HeadingOptions headingOptions(const config::Scenario& s);

/// Initial yaw of drone `id`: towards its goal (0 when the goal is straight above or below).
double initialYaw(const config::Scenario& s, int id);

}  // namespace swarmplan::setup
