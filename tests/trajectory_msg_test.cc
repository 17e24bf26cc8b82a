#include "swarmplan/traj/trajectory_msg.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

namespace swarmplan::traj {
namespace {

TrajectoryMsg validMsg() {
  TrajectoryMsg m;
  m.agent_id = 7;
  m.seq = 123456789012345ULL;
  m.kind = TrajectoryMsg::Kind::kCommitted;
  m.stamp_s = 12.5;
  m.start_time_s = 12.75;
  m.dt_s = 0.2;
  m.degree = 3;
  for (int i = 0; i < 8; ++i) m.control_points.push_back(Vec3(0.1 * i, -0.3 * i, 1.0 + 1e-3 * i));
  m.radius_m = 0.25;
  return m;
}

TEST(TrajectoryMsg, ValidMessagePasses) { EXPECT_EQ(validMsg().validate(), std::nullopt); }

TEST(TrajectoryMsg, RejectsBadMessagesWithReasons) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    const char* what;
    void (*mutate)(TrajectoryMsg&);
    const char* reason_contains;
  };
  const Case cases[] = {
      {"nan point", [](TrajectoryMsg& m) { m.control_points[3].y() = std::nan(""); }, "finite"},
      {"inf point",
       [](TrajectoryMsg& m) { m.control_points[0].z() = std::numeric_limits<double>::infinity(); },
       "finite"},
      {"degree", [](TrajectoryMsg& m) { m.degree = 2; }, "degree"},
      {"too many", [](TrajectoryMsg& m) { m.control_points.resize(513, Vec3::Zero()); }, "limit"},
      {"too few", [](TrajectoryMsg& m) { m.control_points.resize(3); }, "at least"},
      {"zero dt", [](TrajectoryMsg& m) { m.dt_s = 0.0; }, "dt"},
      {"negative dt", [](TrajectoryMsg& m) { m.dt_s = -0.1; }, "dt"},
      {"huge dt", [](TrajectoryMsg& m) { m.dt_s = 11.0; }, "dt"},
      {"nan dt", [](TrajectoryMsg& m) { m.dt_s = std::nan(""); }, "dt"},
      {"zero radius", [](TrajectoryMsg& m) { m.radius_m = 0.0; }, "radius"},
      {"big radius", [](TrajectoryMsg& m) { m.radius_m = 10.5; }, "radius"},
      {"inf start",
       [](TrajectoryMsg& m) { m.start_time_s = std::numeric_limits<double>::infinity(); },
       "start_time"},
      {"nan stamp", [](TrajectoryMsg& m) { m.stamp_s = std::nan(""); }, "stamp"},
  };
  (void)nan;
  (void)inf;
  for (const Case& c : cases) {
    TrajectoryMsg m = validMsg();
    c.mutate(m);
    const auto reason = m.validate();
    ASSERT_TRUE(reason.has_value()) << c.what;
    EXPECT_NE(reason->find(c.reason_contains), std::string::npos) << c.what << ": " << *reason;
  }
}

TEST(TrajectoryMsg, JsonRoundTrip) {
  const TrajectoryMsg m = validMsg();
  const std::string text = toJsonString(m);
  TrajectoryMsg back;
  ASSERT_EQ(fromJsonString(text, &back), std::nullopt) << text;
  EXPECT_EQ(back, m);  // doubles round-trip exactly through nlohmann's shortest representation
  const auto j = nlohmann::json::parse(text);
  EXPECT_EQ(j.at("kind"), "committed");
  EXPECT_EQ(j.at("agent"), 7);
  EXPECT_EQ(j.at("control_points").size(), 8u);
  EXPECT_EQ(j.at("control_points")[1].size(), 3u);
}

TEST(TrajectoryMsg, BsplineConversion) {
  const TrajectoryMsg m = validMsg();
  const UniformBspline s = m.toBspline();
  EXPECT_DOUBLE_EQ(s.startTime(), m.start_time_s);
  EXPECT_DOUBLE_EQ(s.knotSpan(), m.dt_s);
  const TrajectoryMsg back =
      TrajectoryMsg::fromBspline(s, m.agent_id, m.seq, m.kind, m.stamp_s, m.radius_m);
  EXPECT_EQ(back, m);
  const PeerTrajectory peer = m.toPeer();
  EXPECT_EQ(peer.agent_id, 7);
  EXPECT_DOUBLE_EQ(peer.radius_m, 0.25);
}

TEST(TrajectoryMsg, GarbageJsonRejectedWithoutThrowing) {
  const std::string valid = toJsonString(validMsg());
  auto with = [&](const char* key, nlohmann::json value) {
    auto j = nlohmann::json::parse(valid);
    j[key] = std::move(value);
    return j.dump();
  };
  auto without = [&](const char* key) {
    auto j = nlohmann::json::parse(valid);
    j.erase(key);
    return j.dump();
  };
  const std::string inputs[] = {
      "",
      "{",
      "not json",
      "[1,2,3]",
      "null",
      "42",
      "{}",
      with("kind", "maybe"),
      with("kind", 3),
      with("agent", "seven"),
      with("agent", 1e40),
      with("seq", -1),
      with("dt", nullptr),
      with("dt", 0.0),
      with("degree", 2),
      with("degree", 3.5),
      with("radius", "big"),
      with("control_points", "none"),
      with("control_points", nlohmann::json::array({nlohmann::json::array({1, 2})})),
      with("control_points", nlohmann::json::array({nlohmann::json::array({1, 2, "x"})})),
      with("control_points",
           nlohmann::json::array({nlohmann::json::array({1, 2, nullptr}), 1, 2, 3})),
      with("control_points", nlohmann::json::array()),
      without("stamp"),
      without("control_points"),
      std::string(valid.begin(), valid.begin() + static_cast<long>(valid.size() / 2)),
      std::string(10000, '['),
  };
  for (const std::string& in : inputs) {
    TrajectoryMsg out;
    std::optional<std::string> reason;
    EXPECT_NO_THROW(reason = fromJsonString(in, &out)) << in.substr(0, 80);
    EXPECT_TRUE(reason.has_value()) << in.substr(0, 80);
  }
}

TEST(TrajectoryMsg, NonFiniteSerializesAsNullAndIsRejected) {
  TrajectoryMsg m = validMsg();
  m.control_points[2].x() = std::numeric_limits<double>::infinity();
  TrajectoryMsg out;
  const auto reason = fromJsonString(toJsonString(m), &out);
  ASSERT_TRUE(reason.has_value());
  EXPECT_NE(reason->find("control point 2"), std::string::npos) << *reason;
}

TEST(TrajectoryMsg, TooManyPointsRejectedBeforeParsingThem) {
  TrajectoryMsg m = validMsg();
  m.control_points.resize(600, Vec3(1, 2, 3));
  TrajectoryMsg out;
  const auto reason = fromJsonString(toJsonString(m), &out);
  ASSERT_TRUE(reason.has_value());
  EXPECT_NE(reason->find("limit"), std::string::npos) << *reason;
}

}  // namespace
}  // namespace swarmplan::traj
