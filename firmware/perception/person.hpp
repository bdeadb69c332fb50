#pragma once
// What perception tells the game about one tracked person. Agreed between firmware/perception (producer)
// and firmware/game (consumer).

#include <cstdint>

#include "firmware/core/time.hpp"
#include "firmware/core/vec2.hpp"

namespace robogame::perception {

struct PersonEstimate {
  std::uint32_t track_id = 0;  // stable while the track lives; 0 = none
  core::Vec2 position;         // metres, odometry frame
  core::Vec2 velocity;         // m/s, odometry frame
  double heading = 0.0;        // body heading in the odometry frame (radians), held while standing
  bool heading_from_motion = false;
  double position_variance_xx = 0.0;  // m^2, from the Kalman filter
  double position_variance_xy = 0.0;
  double position_variance_yy = 0.0;
  core::TimePoint stamp{};  // time of the last scan that updated the track
  // Added by the tracker (firmware/perception/tracker.hpp):
  double velocity_variance_xx = 0.0;  // (m/s)^2, from the Kalman filter
  double velocity_variance_xy = 0.0;
  double velocity_variance_yy = 0.0;
  std::uint8_t legs_seen = 0;      // legs that supported the latest update: 0 (coasting), 1 or 2
  std::uint16_t missed_scans = 0;  // consecutive scans without a measurement
  bool is_player = false;          // the track the game is played with (see PersonTracker::player)
};

}  // namespace robogame::perception
