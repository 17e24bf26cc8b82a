// What an Agent publishes, and how its committed trajectory is trimmed (docs/design.md, "The
// Agent"): the hover announced at the first step, each `new` trajectory handed to the delay
// check, each `committed` one, a brake at the step after it was committed, and the committed
// trajectory again when nothing went out as committed for republish_period_s (loss recovery,
// never while a `new` one is under check). Every message carries the next sequence number of
// the drone and is trimmed to history_s behind its stamp, so receivers take its start time.
#pragma once

#include <cstdint>
#include <vector>

#include "swarmplan/common/types.h"
#include "swarmplan/traj/trajectory_msg.h"
#include "swarmplan/traj/uniform_bspline.h"

namespace swarmplan::swarm {

struct OutboxOptions {
  int id = 0;                       ///< the sender (AgentOptions::id)
  double radius_m = 0.2;            ///< sent with every message
  double history_s = 1.0;           ///< trajectory kept behind now (AgentOptions::history_s)
  double republish_period_s = 0.5;  ///< AgentOptions::republish_period_s; 0: never
};

class Outbox {
 public:
  /// An outbox whose drone starts at t0 (the republish period counts from then).
  Outbox(OutboxOptions options, TimeS t0);

  /// The first thing a step publishes, before its phases: a brake committed since the last step
  /// (queueBrake), else, at the very first publication, the committed trajectory (the hover at
  /// the start: a drone whose first replans fail is still known to its peers).
  void publishOpening(const traj::UniformBspline& committed, TimeS now,
                      std::vector<traj::TrajectoryMsg>* out);
  /// A brake was committed: the next publishOpening() sends it as a `brake`.
  void queueBrake() { brake_queued_ = true; }
  /// A new trajectory for the peers' delay checks (`new`).
  void publishNew(const traj::UniformBspline& pending, TimeS now,
                  std::vector<traj::TrajectoryMsg>* out);
  /// The trajectory now executed (`committed`).
  void publishCommitted(const traj::UniformBspline& committed, TimeS now,
                        std::vector<traj::TrajectoryMsg>* out);
  /// Loss recovery: `committed` again when nothing went out as committed (or brake) for
  /// republish_period_s, unless a `new` trajectory is under the delay check (a committed message
  /// would replace the peers' copy of it). Returns true when it republished.
  bool republishIfDue(const traj::UniformBspline& committed, TimeS now, bool under_check,
                      std::vector<traj::TrajectoryMsg>* out);

  /// A message of `spline` stamped `now` with the next sequence number, its knots before
  /// now - history_s - 1 s dropped (trimmedForMessage).
  traj::TrajectoryMsg make(const traj::UniformBspline& spline, traj::TrajectoryMsg::Kind kind,
                           TimeS now);

  [[nodiscard]] int published() const { return published_; }
  [[nodiscard]] int republished() const { return republished_; }
  [[nodiscard]] bool brakeQueued() const { return brake_queued_; }
  /// The sequence number of the last message made (0: none yet).
  [[nodiscard]] std::uint64_t lastSeq() const { return seq_; }
  [[nodiscard]] const OutboxOptions& options() const { return options_; }

 private:
  OutboxOptions options_;
  std::uint64_t seq_ = 0;
  int published_ = 0;
  int republished_ = 0;
  bool brake_queued_ = false;
  TimeS last_committed_pub_s_ = 0.0;  // last publication of a `committed` or `brake` message
};

/// Drops the knots of *committed more than history_s behind `now` (keeping degree + 1 control
/// points): the same spline from now - history_s on.
void trimHistory(traj::UniformBspline* committed, TimeS now, double history_s);

/// `spline` as it goes out at `now`: receivers take start times within a window of their now
/// (message_check.h), so a committed trajectory not trimmed for long (kept after failed checks,
/// or at the goal) goes out trimmed to history_s + 1 s behind now, with rest points appended to
/// cover now. Its shape from then on is the same; an untrimmed spline is returned as it is.
[[nodiscard]] traj::UniformBspline trimmedForMessage(const traj::UniformBspline& spline, TimeS now,
                                                     double history_s);

}  // namespace swarmplan::swarm
