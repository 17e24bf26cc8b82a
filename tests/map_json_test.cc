#include "swarmplan/map/map_json.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "swarmplan/map/forest_generator.h"

namespace swarmplan::map {
namespace {

using nlohmann::json;

WorldMap sampleWorld() {
  WorldMap w;
  w.bounds.min = Vec3(-20.0, -15.0, 0.0);
  w.bounds.max = Vec3(20.0, 15.0, 2.0);
  w.resolution_m = 0.2;
  w.obstacles = generateForest(w.bounds, ForestOptions(), {Vec3(-18, 0, 1)}, 5);
  return w;
}

TEST(MapJson, ExactFormat) {
  WorldMap w;
  w.bounds.min = Vec3(0, 0, 0);
  w.bounds.max = Vec3(4, 3, 2);
  w.resolution_m = 0.25;
  Box b;
  b.min = Vec3(1, 1, 0);
  b.max = Vec3(1.5, 2, 2);
  Cylinder c;
  c.center = Vec2(3, 1);
  c.radius_m = 0.5;
  c.z_min_m = 0;
  c.z_max_m = 1.5;
  w.obstacles = {b, c};
  const json expected = json::parse(R"({"bounds":{"min":[0,0,0],"max":[4,3,2]},"resolution":0.25,
    "obstacles":[{"type":"box","min":[1,1,0],"max":[1.5,2,2]},
    {"type":"cylinder","center":[3,1],"radius":0.5,"z_min":0,"z_max":1.5}]})");
  EXPECT_EQ(toJson(w), expected);
}

TEST(MapJson, RoundTripIsExact) {
  const WorldMap w = sampleWorld();
  const std::string text = toJson(w).dump();
  const WorldMap back = worldFromJson(json::parse(text));
  EXPECT_EQ(back.bounds.min, w.bounds.min);
  EXPECT_EQ(back.bounds.max, w.bounds.max);
  EXPECT_EQ(back.resolution_m, w.resolution_m);
  ASSERT_EQ(back.obstacles.size(), w.obstacles.size());
  EXPECT_EQ(toJson(back).dump(), text);
  for (std::size_t n = 0; n < w.obstacles.size(); ++n) {
    const Box a = boundingBox(w.obstacles[n]), b = boundingBox(back.obstacles[n]);
    EXPECT_EQ(a.min, b.min);
    EXPECT_EQ(a.max, b.max);
    EXPECT_EQ(w.obstacles[n].index(), back.obstacles[n].index());
  }
}

// Applies `edit` to a valid document and expects an error naming `field`.
void expectRejected(const std::function<void(json&)>& edit, const std::string& field) {
  json j = toJson(sampleWorld());
  edit(j);
  try {
    worldFromJson(j);
    ADD_FAILURE() << "accepted a document with a bad " << field;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'" + field + "'"), std::string::npos) << e.what();
  }
}

TEST(MapJson, MalformedFieldsThrowNamingTheField) {
  expectRejected([](json& j) { j.erase("resolution"); }, "resolution");
  expectRejected([](json& j) { j["resolution"] = -0.1; }, "resolution");
  expectRejected([](json& j) { j["resolution"] = "0.2"; }, "resolution");
  expectRejected([](json& j) { j["bounds"]["min"] = json::array({1, 2}); }, "bounds.min");
  expectRejected([](json& j) { j["bounds"]["max"][2] = nullptr; }, "bounds.max[2]");
  expectRejected([](json& j) { j["bounds"]["max"] = j["bounds"]["min"]; }, "bounds");
  expectRejected([](json& j) { j["obstacles"] = json::object(); }, "obstacles");
  expectRejected([](json& j) { j["obstacles"][0]["type"] = "sphere"; }, "obstacles[0].type");
  expectRejected([](json& j) { j["obstacles"][3].erase("max"); }, "obstacles[3].max");
  expectRejected([](json& j) { j["obstacles"][120]["radius"] = 0.0; }, "obstacles[120].radius");
  expectRejected([](json& j) { j["obstacles"][120]["center"] = 1.0; }, "obstacles[120].center");
  expectRejected([](json& j) { j["obstacles"][120]["height"] = 1.0; }, "obstacles[120].height");
  expectRejected([](json& j) { j["extra"] = 1; }, "extra");
  EXPECT_THROW(worldFromJson(json::array()), std::runtime_error);
}

}  // namespace
}  // namespace swarmplan::map
