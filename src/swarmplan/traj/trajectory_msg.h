// TrajectoryMsg: the unit agents broadcast (RMADER-style two-step publication: a `new`
// trajectory under Delay Check, then `committed`). Pure data + validation + JSON codec.
#pragma once

#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "swarmplan/common/types.h"
#include "swarmplan/traj/peer_trajectory.h"
#include "swarmplan/traj/uniform_bspline.h"

namespace swarmplan::traj {

/// Limits a received message must satisfy (a receiver never trusts the sender).
struct TrajectoryMsgLimits {
  int max_control_points = 512;
  /// Only cubic splines are exchanged.
  int required_degree = 3;
  /// dt must lie in (0, max_dt_s].
  double max_dt_s = 10.0;
  /// radius must lie in (0, max_radius_m].
  double max_radius_m = 10.0;
};

struct TrajectoryMsg {
  /// kNew: under the sender's delay check. kCommitted: executed. kBrake: executed too, an
  /// emergency stop committed without a delay check, which receivers re-check at once with
  /// priority (docs/design.md, "The emergency brake").
  enum class Kind { kNew, kCommitted, kBrake };

  int agent_id = -1;
  std::uint64_t seq = 0;
  Kind kind = Kind::kNew;
  /// Sender time when the message was created, seconds.
  double stamp_s = 0.0;
  /// Absolute start time t0 of the spline, seconds.
  double start_time_s = 0.0;
  /// Knot span, seconds.
  double dt_s = 0.1;
  int degree = 3;
  std::vector<Vec3> control_points;
  /// Sender body radius, metres.
  double radius_m = 0.2;

  /// nullopt when the message satisfies `limits`, else a readable reason.
  [[nodiscard]] std::optional<std::string> validate(const TrajectoryMsgLimits& limits = {}) const;

  /// The spline (throws UsageError when the message is structurally invalid; validate first).
  [[nodiscard]] UniformBspline toBspline() const;
  [[nodiscard]] PeerTrajectory toPeer() const;
  static TrajectoryMsg fromBspline(const UniformBspline& spline, int agent_id, std::uint64_t seq,
                                   Kind kind, double stamp_s, double radius_m);

  /// The sender executes this trajectory (committed or brake): it replaces the sender's entries.
  [[nodiscard]] bool isCommitted() const { return kind != Kind::kNew; }

  bool operator==(const TrajectoryMsg& other) const = default;
};

[[nodiscard]] const char* toString(TrajectoryMsg::Kind kind);

/// {"agent","seq","kind":"new"|"committed"|"brake","stamp","start_time","dt","degree",
///  "control_points":[[x,y,z],...],"radius"}. Non-finite numbers are written as null (JSON has
/// no NaN) and so are rejected by the parser.
[[nodiscard]] nlohmann::json toJson(const TrajectoryMsg& msg);
[[nodiscard]] std::string toJsonString(const TrajectoryMsg& msg);

/// Parses and validates against `limits`. Never throws on bad input: returns nullopt on success
/// (and fills *out), else the reason (*out is then unspecified). out must not be null.
std::optional<std::string> fromJson(const nlohmann::json& j, TrajectoryMsg* out,
                                    const TrajectoryMsgLimits& limits = {});
std::optional<std::string> fromJsonString(std::string_view text, TrajectoryMsg* out,
                                          const TrajectoryMsgLimits& limits = {});

}  // namespace swarmplan::traj
