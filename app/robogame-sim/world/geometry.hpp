#pragma once
// What a laser can hit, as a slice of the world at the laser's height: wall pieces and box sides as
// segments, pillars, table legs and people's legs as circles. Ray casting against them, one ray at a time
// (the laser model casts whole scans faster with the same tests, see laser_model.hpp).

#include <limits>
#include <span>

#include "firmware/core/vec2.hpp"

namespace robogame::sim {

struct Segment {
  core::Vec2 a;
  core::Vec2 b;
};

struct Circle {
  core::Vec2 centre;
  double radius = 0.0;
};

inline constexpr double kNoHit = std::numeric_limits<double>::infinity();

// Distance along the unit ray (origin, dir) to the segment. Returns kNoHit when the ray misses it or runs
// parallel to it.
double ray_segment(core::Vec2 origin, core::Vec2 dir, const Segment& s);

// Distance along the unit ray to the first crossing of the circle's boundary from outside. Returns kNoHit
// when the ray misses it or starts inside it (a sensor inside an object sees nothing of it).
double ray_circle(core::Vec2 origin, core::Vec2 dir, const Circle& c);

// Nearest hit over all segments and circles. Returns kNoHit when nothing is hit.
double ray_cast(core::Vec2 origin, core::Vec2 dir, std::span<const Segment> segments,
                std::span<const Circle> circles);

// Distance from point p to the segment. Returns it (0 on the segment).
double point_segment_distance(core::Vec2 p, const Segment& s);

}  // namespace robogame::sim
