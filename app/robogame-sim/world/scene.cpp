#include "app/robogame-sim/world/scene.hpp"

#include <algorithm>

namespace robogame::sim {

bool Scene::collides(core::Vec2 p, double r) const {
  for (const Segment& s : segments) {
    if (point_segment_distance(p, s) < r) {
      return true;
    }
  }
  for (const Circle& c : circles) {
    if (core::distance(p, c.centre) < r + c.radius) {
      return true;
    }
  }
  return false;
}

double Scene::clearance(core::Vec2 p) const {
  double c = 1e9;
  for (const Segment& s : segments) {
    c = std::min(c, point_segment_distance(p, s));
  }
  for (const Circle& k : circles) {
    c = std::min(c, core::distance(p, k.centre) - k.radius);
  }
  return c;
}

bool Scene::inside(core::Vec2 p, double margin) const {
  return p.x >= margin && p.y >= margin && p.x <= width_m - margin && p.y <= depth_m - margin;
}

}  // namespace robogame::sim
