#include "app/robogame-sim/sim/scene.hpp"

#include "app/files/regular_file.hpp"

#include <cmath>
#include <set>
#include <sstream>

#include <toml++/toml.h>

namespace robogame::sim {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

class SceneReader {
 public:
  SceneReader(std::string_view source, std::vector<std::string>& errors) : source_(source), errors_(errors) {}

  void error(const toml::node* where, const std::string& key, const std::string& what) {
    std::ostringstream s;
    s << source_;
    if (where != nullptr && where->source().begin.line > 0) {
      s << ':' << where->source().begin.line;
    }
    s << ": " << key << ": " << what;
    errors_.push_back(s.str());
  }

  // A number in [min, max] under table[key]; missing keys take the fallback unless required.
  double number(const toml::table& t, const std::string& path, std::string_view key, double fallback,
                double min, double max, bool required) {
    const std::string full = path + "." + std::string(key);
    const toml::node* n = t.get(key);
    if (n == nullptr) {
      if (required) {
        error(&t, full, "missing (a number is required)");
      }
      return fallback;
    }
    std::optional<double> v = n->value<double>();
    if (!v || !(n->is_floating_point() || n->is_integer())) {
      error(n, full, "must be a number");
      return fallback;
    }
    if (!std::isfinite(*v) || *v < min || *v > max) {
      std::ostringstream s;
      s << "is " << *v << ", allowed " << min << " to " << max;
      error(n, full, s.str());
      return fallback;
    }
    return *v;
  }

  void only_keys(const toml::table& t, const std::string& path,
                 std::initializer_list<std::string_view> keys) {
    std::set<std::string_view> allowed(keys);
    for (const auto& [k, v] : t) {
      if (allowed.count(k.str()) == 0) {
        error(&v, path.empty() ? std::string(k.str()) : path + "." + std::string(k.str()), "unknown key");
      }
    }
  }

 private:
  std::string_view source_;
  std::vector<std::string>& errors_;
};

void add_walls(Scene& s) {
  const double w = s.width_m;
  const double d = s.depth_m;
  s.segments.insert(s.segments.begin(), {Segment{{0, 0}, {w, 0}}, Segment{{w, 0}, {w, d}},
                                         Segment{{w, d}, {0, d}}, Segment{{0, d}, {0, 0}}});
}

void add_box(Scene& s, double x0, double y0, double x1, double y1) {
  s.segments.push_back({{x0, y0}, {x1, y0}});
  s.segments.push_back({{x1, y0}, {x1, y1}});
  s.segments.push_back({{x1, y1}, {x0, y1}});
  s.segments.push_back({{x0, y1}, {x0, y0}});
}

core::Pose2 read_pose(SceneReader& r, const toml::table* t, const std::string& path, core::Pose2 fallback) {
  if (t == nullptr) {
    return fallback;
  }
  r.only_keys(*t, path, {"x", "y", "heading_deg"});
  const double x = r.number(*t, path, "x", fallback.position.x, -100, 100, false);
  const double y = r.number(*t, path, "y", fallback.position.y, -100, 100, false);
  const double h = r.number(*t, path, "heading_deg", fallback.heading / kDegToRad, -360, 360, false);
  return {x, y, h * kDegToRad};
}

}  // namespace

SceneLoadResult parse_scene(std::string_view toml_text, std::string_view source_name) {
  SceneLoadResult result;
  Scene& s = result.scene;
  s.segments.clear();
  s.circles.clear();
  toml::table root;
  try {
    root = toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& err) {
    std::ostringstream m;
    m << source_name << ':' << err.source().begin.line << ": <syntax>: " << err.description();
    result.errors.push_back(m.str());
    return result;
  }
  SceneReader r(source_name, result.errors);
  r.only_keys(root, "", {"name", "room", "robot", "person", "wall", "box", "circle"});
  if (const toml::node* n = root.get("name")) {
    if (auto v = n->value<std::string>()) {
      s.name = *v;
    } else {
      r.error(n, "name", "must be a string");
    }
  }
  if (const toml::table* room = root["room"].as_table()) {
    r.only_keys(*room, "room", {"width_m", "depth_m"});
    s.width_m = r.number(*room, "room", "width_m", s.width_m, 1.0, 50.0, true);
    s.depth_m = r.number(*room, "room", "depth_m", s.depth_m, 1.0, 50.0, true);
  } else {
    r.error(&root, "room", "missing table [room] with width_m and depth_m");
  }
  add_walls(s);
  s.robot_start = read_pose(r, root["robot"].as_table(), "robot", {s.width_m * 0.3, s.depth_m * 0.5, 0.0});
  s.person_start = read_pose(r, root["person"].as_table(), "person",
                             {s.width_m * 0.7, s.depth_m * 0.5, 3.14159265358979323846});

  auto each = [&](std::string_view key, auto&& fn) {
    const toml::node* n = root.get(key);
    if (n == nullptr) {
      return;
    }
    const toml::array* arr = n->as_array();
    if (arr == nullptr) {
      r.error(n, std::string(key), "must be an array of tables ([[" + std::string(key) + "]])");
      return;
    }
    std::size_t i = 0;
    for (const toml::node& item : *arr) {
      const std::string path = std::string(key) + "[" + std::to_string(i++) + "]";
      if (const toml::table* t = item.as_table()) {
        fn(*t, path);
      } else {
        r.error(&item, path, "must be a table");
      }
    }
  };
  each("wall", [&](const toml::table& t, const std::string& path) {
    r.only_keys(t, path, {"x1", "y1", "x2", "y2"});
    const double x1 = r.number(t, path, "x1", 0, -100, 100, true);
    const double y1 = r.number(t, path, "y1", 0, -100, 100, true);
    const double x2 = r.number(t, path, "x2", 0, -100, 100, true);
    const double y2 = r.number(t, path, "y2", 0, -100, 100, true);
    s.segments.push_back({{x1, y1}, {x2, y2}});
  });
  each("box", [&](const toml::table& t, const std::string& path) {
    r.only_keys(t, path, {"x_min", "y_min", "x_max", "y_max"});
    const double x0 = r.number(t, path, "x_min", 0, -100, 100, true);
    const double y0 = r.number(t, path, "y_min", 0, -100, 100, true);
    const double x1 = r.number(t, path, "x_max", 0, -100, 100, true);
    const double y1 = r.number(t, path, "y_max", 0, -100, 100, true);
    if (x1 <= x0 || y1 <= y0) {
      r.error(&t, path, "x_max and y_max must be larger than x_min and y_min");
      return;
    }
    add_box(s, x0, y0, x1, y1);
  });
  each("circle", [&](const toml::table& t, const std::string& path) {
    r.only_keys(t, path, {"x", "y", "radius"});
    const double x = r.number(t, path, "x", 0, -100, 100, true);
    const double y = r.number(t, path, "y", 0, -100, 100, true);
    const double rad = r.number(t, path, "radius", 0.02, 0.005, 5.0, true);
    s.circles.push_back({{x, y}, rad});
  });
  if (result.errors.empty()) {
    // 0.25 m: the robot's radius; 0.2 m: a person's.
    if (!s.inside(s.robot_start.position, 0.25) || s.collides(s.robot_start.position, 0.25)) {
      r.error(nullptr, "robot", "the robot's start lies outside the room or in an obstacle");
    }
    if (!s.inside(s.person_start.position, 0.2) || s.collides(s.person_start.position, 0.2)) {
      r.error(nullptr, "person", "the person's start lies outside the room or in an obstacle");
    }
  }
  return result;
}

SceneLoadResult load_scene_file(const std::string& path) {
  std::string text;
  std::string error;
  if (!files::read_regular_file(path, "scene file", files::kMaxSceneBytes, text, error)) {
    SceneLoadResult result;
    result.errors.push_back(path + ": <file>: " + error);
    return result;
  }
  return parse_scene(text, path);
}

Scene default_scene() {
  Scene s;
  s.name = "lab";
  s.width_m = 7.0;
  s.depth_m = 6.0;
  add_walls(s);
  add_box(s, 0.0, 4.9, 1.6, 6.0);  // a cupboard in a corner
  // A table's four legs (the laser at 0.35 m passes under the top).
  for (const core::Vec2 leg : {core::Vec2{5.6, 0.6}, {6.6, 0.6}, {5.6, 1.4}, {6.6, 1.4}}) {
    s.circles.push_back({leg, 0.025});
  }
  s.circles.push_back({{3.5, 5.3}, 0.15});  // a pillar
  s.robot_start = {2.0, 3.0, 0.0};
  s.person_start = {5.0, 3.2, 3.14159265358979323846};
  return s;
}

}  // namespace robogame::sim
