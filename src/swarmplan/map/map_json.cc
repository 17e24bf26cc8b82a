#include "swarmplan/map/map_json.h"

#include <cmath>
#include <initializer_list>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace swarmplan::map {
namespace {

using nlohmann::json;

json arr(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }
json arr(const Vec2& v) { return json::array({v.x(), v.y()}); }

[[noreturn]] void fail(const std::string& field, const std::string& what) {
  throw std::runtime_error(fmt::format("map.json: field '{}' {}", field, what));
}

// Object with exactly the listed keys (all required).
void expectKeys(const json& j, const std::string& field, std::initializer_list<const char*> keys) {
  if (!j.is_object()) fail(field, "must be an object");
  for (const char* k : keys) {
    if (!j.contains(k)) fail(field.empty() ? k : field + "." + k, "is missing");
  }
  for (const auto& item : j.items()) {
    bool known = false;
    for (const char* k : keys) known = known || item.key() == k;
    if (!known) fail(field.empty() ? item.key() : field + "." + item.key(), "is not a known key");
  }
}

double number(const json& j, const std::string& field) {
  if (!j.is_number()) fail(field, fmt::format("must be a number, got {}", j.dump()));
  const double v = j.get<double>();
  if (!std::isfinite(v)) fail(field, "must be finite");
  return v;
}

template <int N>
Eigen::Matrix<double, N, 1> vec(const json& j, const std::string& field) {
  if (!j.is_array() || j.size() != N) {
    fail(field, fmt::format("must be an array of {} numbers, got {}", N, j.dump()));
  }
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v[i] = number(j[i], fmt::format("{}[{}]", field, i));
  return v;
}

}  // namespace

nlohmann::json toJson(const WorldMap& world) {
  json obstacles = json::array();
  for (const auto& o : world.obstacles) {
    if (const auto* b = std::get_if<Box>(&o)) {
      obstacles.push_back({{"type", "box"}, {"min", arr(b->min)}, {"max", arr(b->max)}});
    } else {
      const auto& c = std::get<Cylinder>(o);
      obstacles.push_back({{"type", "cylinder"},
                           {"center", arr(c.center)},
                           {"radius", c.radius_m},
                           {"z_min", c.z_min_m},
                           {"z_max", c.z_max_m}});
    }
  }
  return {{"bounds", {{"min", arr(world.bounds.min)}, {"max", arr(world.bounds.max)}}},
          {"resolution", world.resolution_m},
          {"obstacles", obstacles}};
}

WorldMap worldFromJson(const nlohmann::json& j) {
  WorldMap world;
  expectKeys(j, "", {"bounds", "resolution", "obstacles"});
  expectKeys(j["bounds"], "bounds", {"min", "max"});
  world.bounds.min = vec<3>(j["bounds"]["min"], "bounds.min");
  world.bounds.max = vec<3>(j["bounds"]["max"], "bounds.max");
  if (!(world.bounds.min.array() < world.bounds.max.array()).all()) {
    fail("bounds", "must have min < max on every axis");
  }
  world.resolution_m = number(j["resolution"], "resolution");
  if (world.resolution_m <= 0.0) fail("resolution", "must be > 0");
  const json& obstacles = j["obstacles"];
  if (!obstacles.is_array()) fail("obstacles", "must be an array");
  for (std::size_t n = 0; n < obstacles.size(); ++n) {
    const json& o = obstacles[n];
    const std::string field = fmt::format("obstacles[{}]", n);
    if (!o.is_object() || !o.contains("type") || !o["type"].is_string()) {
      fail(field + ".type", "must be \"box\" or \"cylinder\"");
    }
    const std::string type = o["type"].get<std::string>();
    if (type == "box") {
      expectKeys(o, field, {"type", "min", "max"});
      Box b;
      b.min = vec<3>(o["min"], field + ".min");
      b.max = vec<3>(o["max"], field + ".max");
      if (!(b.min.array() <= b.max.array()).all()) fail(field, "must have min <= max");
      world.obstacles.emplace_back(b);
    } else if (type == "cylinder") {
      expectKeys(o, field, {"type", "center", "radius", "z_min", "z_max"});
      Cylinder c;
      c.center = vec<2>(o["center"], field + ".center");
      c.radius_m = number(o["radius"], field + ".radius");
      c.z_min_m = number(o["z_min"], field + ".z_min");
      c.z_max_m = number(o["z_max"], field + ".z_max");
      if (c.radius_m <= 0.0) fail(field + ".radius", "must be > 0");
      if (c.z_min_m > c.z_max_m) fail(field, "must have z_min <= z_max");
      world.obstacles.emplace_back(c);
    } else {
      fail(field + ".type", fmt::format("must be \"box\" or \"cylinder\", got \"{}\"", type));
    }
  }
  return world;
}

}  // namespace swarmplan::map
