#include "app/robogame-sim/world/scene.hpp"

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

bool Scene::inside(core::Vec2 p, double margin) const {
  return p.x >= margin && p.y >= margin && p.x <= width_m - margin && p.y <= depth_m - margin;
}

}  // namespace robogame::sim
