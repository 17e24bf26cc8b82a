// Replay data of a run directory, shared by `swarmplan view` (embedded in the HTML page) and
// `swarmplan export` (handed to the MCAP writer): the world, every drone's states, every
// published trajectory pre-sampled with traj::UniformBspline, and a timeline of events.
//
// Reads RUN_DIR/summary.json, states.csv, trajectories.jsonl and map.json, as written by
// `swarmplan sim`, `swarmplan launch` and the sample runs of `swarmplan bench`.
//
// JSON layout (all lengths in metres, times in seconds of the run's clock):
//   format    "swarmplan-replay-1"
//   run       {dir, scenario, mode, delay_ms, num_agents, t_start, t_end, state_step_s}
//   bounds    {min: [x,y,z], max: [x,y,z]}
//   obstacles [{type: "box", min, max} | {type: "cylinder", center: [x,y], radius, z_min, z_max}]
//   agents    [{id, radius, summary: that drone's entry of summary.json without "events"}]
//   times     [t_0, t_1, ...] (states.csv decimated to state_step_s)
//   states    [[x,y,z,vx,vy,vz of drone 0, then drone 1, ...] per time]
//   trajectories [per drone: [{t, kind: "new"|"committed", seq, t0, dt, points: [x,y,z,...]}]]
//             t is the publication stamp; points sample the spline from max(stamp, start) to its
//             end every dt (the last point is the end), time-ordered by t
//   events    [{t, kind, agents: [i] or [i, j], text}] time-ordered; kinds: the agents' own
//             (common/agent_event_kind.h: delay_check_failure, emergency_stop, give_way, from
//             summary.json's per-drone "events" when the run recorded them), collision,
//             obstacle_collision (start of each contact, recomputed from states.csv with the
//             drones' radii), closest_approach
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace swarmplan::viz {

struct ReplayOptions {
  /// States are kept every this many seconds (at least one per states.csv instant).
  double state_step_s = 0.05;
  /// Trajectories are sampled every this many seconds.
  double trajectory_step_s = 0.1;
  /// Radius of a drone that published no trajectory (the radius is read from its messages).
  double default_radius_m = 0.2;
};

/// Builds the replay data of run_dir. Throws UsageError naming the file on a missing directory or
/// file and on malformed content (JSON syntax, a missing field, an inconsistent states.csv).
[[nodiscard]] nlohmann::json loadReplayData(const std::string& run_dir,
                                            const ReplayOptions& options = {});

}  // namespace swarmplan::viz
