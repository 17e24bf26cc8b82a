#include "swarmplan/traj/trajectory_msg.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "swarmplan/common/check.h"

namespace swarmplan::traj {
namespace {

using nlohmann::json;

json finiteOrNull(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

/// Reads a required numeric field; returns a reason on failure.
std::optional<std::string> readNumber(const json& j, const char* key, double* out) {
  const auto it = j.find(key);
  if (it == j.end()) return fmt::format("missing field '{}'", key);
  if (!it->is_number()) return fmt::format("field '{}' is not a number", key);
  *out = it->get<double>();
  if (!std::isfinite(*out)) return fmt::format("field '{}' is not finite", key);
  return std::nullopt;
}

/// Reads a required integer field within [lo, hi].
template <typename T>
std::optional<std::string> readInteger(const json& j, const char* key, T* out) {
  const auto it = j.find(key);
  if (it == j.end()) return fmt::format("missing field '{}'", key);
  if (!it->is_number_integer()) return fmt::format("field '{}' is not an integer", key);
  if (it->is_number_unsigned()) {
    const auto v = it->get<std::uint64_t>();
    if (v > static_cast<std::uint64_t>(std::numeric_limits<T>::max())) {
      return fmt::format("field '{}' = {} out of range", key, v);
    }
    *out = static_cast<T>(v);
  } else {
    const auto v = it->get<std::int64_t>();
    if (v < static_cast<std::int64_t>(std::numeric_limits<T>::min()) ||
        (v > 0 && static_cast<std::uint64_t>(v) >
                      static_cast<std::uint64_t>(std::numeric_limits<T>::max()))) {
      return fmt::format("field '{}' = {} out of range", key, v);
    }
    *out = static_cast<T>(v);
  }
  return std::nullopt;
}

}  // namespace

const char* toString(TrajectoryMsg::Kind kind) {
  switch (kind) {
    case TrajectoryMsg::Kind::kNew:
      return "new";
    case TrajectoryMsg::Kind::kCommitted:
      return "committed";
    case TrajectoryMsg::Kind::kBrake:
      return "brake";
  }
  return "?";
}

std::optional<std::string> TrajectoryMsg::validate(const TrajectoryMsgLimits& limits) const {
  if (degree != limits.required_degree) {
    return fmt::format("degree {} is not the required {}", degree, limits.required_degree);
  }
  if (!std::isfinite(dt_s) || !(dt_s > 0.0) || dt_s > limits.max_dt_s) {
    return fmt::format("dt {} s not in (0, {}]", dt_s, limits.max_dt_s);
  }
  if (!std::isfinite(radius_m) || !(radius_m > 0.0) || radius_m > limits.max_radius_m) {
    return fmt::format("radius {} m not in (0, {}]", radius_m, limits.max_radius_m);
  }
  if (!std::isfinite(stamp_s)) return fmt::format("stamp {} is not finite", stamp_s);
  if (!std::isfinite(start_time_s)) {
    return fmt::format("start_time {} is not finite", start_time_s);
  }
  const auto count = control_points.size();
  if (count < static_cast<size_t>(degree) + 1) {
    return fmt::format("{} control points, degree {} needs at least {}", count, degree, degree + 1);
  }
  if (count > static_cast<size_t>(limits.max_control_points)) {
    return fmt::format("{} control points exceed the limit {}", count, limits.max_control_points);
  }
  for (size_t i = 0; i < count; ++i) {
    if (!control_points[i].allFinite()) {
      return fmt::format("control point {} is not finite", i);
    }
  }
  return std::nullopt;
}

UniformBspline TrajectoryMsg::toBspline() const {
  return UniformBspline(control_points, start_time_s, dt_s, degree);
}

PeerTrajectory TrajectoryMsg::toPeer() const {
  return PeerTrajectory{toBspline(), radius_m, agent_id};
}

TrajectoryMsg TrajectoryMsg::fromBspline(const UniformBspline& spline, int agent_id,
                                         std::uint64_t seq, Kind kind, double stamp_s,
                                         double radius_m) {
  SP_CHECK(!spline.empty(), "fromBspline: empty spline");
  TrajectoryMsg msg;
  msg.agent_id = agent_id;
  msg.seq = seq;
  msg.kind = kind;
  msg.stamp_s = stamp_s;
  msg.start_time_s = spline.startTime();
  msg.dt_s = spline.knotSpan();
  msg.degree = spline.degree();
  msg.control_points = spline.controlPointVector();
  msg.radius_m = radius_m;
  return msg;
}

json toJson(const TrajectoryMsg& msg) {
  json points = json::array();
  for (const Vec3& q : msg.control_points) {
    points.push_back(json::array({finiteOrNull(q.x()), finiteOrNull(q.y()), finiteOrNull(q.z())}));
  }
  return json{{"agent", msg.agent_id},
              {"seq", msg.seq},
              {"kind", toString(msg.kind)},
              {"stamp", finiteOrNull(msg.stamp_s)},
              {"start_time", finiteOrNull(msg.start_time_s)},
              {"dt", finiteOrNull(msg.dt_s)},
              {"degree", msg.degree},
              {"control_points", std::move(points)},
              {"radius", finiteOrNull(msg.radius_m)}};
}

std::string toJsonString(const TrajectoryMsg& msg) { return toJson(msg).dump(); }

std::optional<std::string> fromJson(const json& j, TrajectoryMsg* out,
                                    const TrajectoryMsgLimits& limits) {
  SP_CHECK(out != nullptr, "fromJson: out must not be null");
  if (!j.is_object()) return std::string("message is not a JSON object");
  TrajectoryMsg msg;
  if (auto e = readInteger(j, "agent", &msg.agent_id)) return e;
  if (auto e = readInteger(j, "seq", &msg.seq)) return e;
  const auto kind = j.find("kind");
  if (kind == j.end() || !kind->is_string()) return std::string("missing or non-string 'kind'");
  const auto& kind_str = kind->get_ref<const std::string&>();
  if (kind_str == "new") {
    msg.kind = TrajectoryMsg::Kind::kNew;
  } else if (kind_str == "committed") {
    msg.kind = TrajectoryMsg::Kind::kCommitted;
  } else if (kind_str == "brake") {
    msg.kind = TrajectoryMsg::Kind::kBrake;
  } else {
    return fmt::format("unknown kind '{}'", kind_str);
  }
  if (auto e = readNumber(j, "stamp", &msg.stamp_s)) return e;
  if (auto e = readNumber(j, "start_time", &msg.start_time_s)) return e;
  if (auto e = readNumber(j, "dt", &msg.dt_s)) return e;
  if (auto e = readInteger(j, "degree", &msg.degree)) return e;
  if (auto e = readNumber(j, "radius", &msg.radius_m)) return e;
  const auto points = j.find("control_points");
  if (points == j.end() || !points->is_array()) {
    return std::string("missing or non-array 'control_points'");
  }
  if (points->size() > static_cast<size_t>(limits.max_control_points)) {
    return fmt::format("{} control points exceed the limit {}", points->size(),
                       limits.max_control_points);
  }
  msg.control_points.reserve(points->size());
  for (size_t i = 0; i < points->size(); ++i) {
    const json& p = (*points)[i];
    if (!p.is_array() || p.size() != 3) {
      return fmt::format("control point {} is not an [x, y, z] array", i);
    }
    Vec3 q;
    for (int a = 0; a < 3; ++a) {
      if (!p[static_cast<size_t>(a)].is_number()) {
        return fmt::format("control point {} has a non-numeric coordinate", i);
      }
      q[a] = p[static_cast<size_t>(a)].get<double>();
    }
    msg.control_points.push_back(q);
  }
  if (auto e = msg.validate(limits)) return e;
  *out = std::move(msg);
  return std::nullopt;
}

std::optional<std::string> fromJsonString(std::string_view text, TrajectoryMsg* out,
                                          const TrajectoryMsgLimits& limits) {
  SP_CHECK(out != nullptr, "fromJsonString: out must not be null");
  const json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return std::string("malformed JSON");
  return fromJson(j, out, limits);
}

}  // namespace swarmplan::traj
