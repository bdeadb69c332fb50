#pragma once
// One case of the case base: what the robot learnt about how one player moves relative to it. Agreed between
// firmware/cbr (owner), firmware/game and hal/store (which persists it field by field).

#include <cstdint>

namespace robogame::cbr {

using PlayerId = std::uint32_t;  // set by the operator; 0 = unknown player
using CaseId = std::uint32_t;    // stable id within one case base, never reused

struct Case {
  CaseId id = 0;
  PlayerId player = 0;
  // The person relative to the robot, in the robot frame (x forward, y left), metres and radians.
  float x = 0.0F;
  float y = 0.0F;
  float heading = 0.0F;  // person's body heading relative to the robot's heading, in [-pi, pi)
  float psi = 0.5F;      // player skill indication in [0, 1]
  std::uint32_t visits = 0;
  std::int64_t updated_ns = 0;  // host monotonic time of the last update (the store keeps wall time too)
};

}  // namespace robogame::cbr
