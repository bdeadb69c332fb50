#pragma once
// Obstacles the laser saw earlier and can no longer see: the robot backs away from the player into the
// laser's blind sector behind it, where the latest scan has nothing. Points that leave the field of view
// are kept in the odometry frame, so the envelope still brakes for a wall the robot turned its back on.
// Fixed capacity, no allocation.

#include <cstddef>
#include <cstdint>
#include <span>

#include "firmware/core/fixed_vector.hpp"
#include "firmware/core/pose2.hpp"
#include "firmware/core/time.hpp"
#include "firmware/core/vec2.hpp"

namespace robogame::motion {

struct BlindMemoryParams {
  bool enabled = true;
  double radius_m = 1.5;  // points farther from the robot than this are forgotten
  // And points older than this (a chair moved, a person walked off). Long: walls do not move, and the
  // sweep found a robot that stood its ground in Evaluate for minutes creep back into a wall it had seen
  // 30 s before and forgotten. A phantom kept too long only keeps the robot off empty floor.
  double max_age_s = 300.0;
  std::size_t decimation = 2;    // every n-th point of a scan is remembered (a wall needs no full resolution)
  double fov_margin_rad = 0.15;  // points this close inside the edge of the view are still remembered
};

class BlindMemory {
 public:
  static constexpr std::size_t kCapacity = 1024;

  // A new scan: the points of the previous one (robot frame at `previous_odometry`) that are now outside
  // the field of view join the memory, remembered points the robot sees again (the new scan covers them),
  // that are too far or too old are dropped. `half_fov_rad` is the laser's half field of view from the
  // robot's forward axis. When full, the newest points are the ones not kept (counted in dropped()).
  void on_new_scan(const BlindMemoryParams& params, double half_fov_rad, std::span<const core::Vec2> previous,
                   const core::Pose2& previous_odometry, const core::Pose2& odometry, core::TimePoint now);

  // A point the robot felt rather than saw (its base stalled against something the laser has not seen, in
  // the odometry frame): kept and forgotten like a remembered one. Returns false when the memory is full.
  bool add_felt(core::Vec2 world, core::TimePoint now);

  // Appends the remembered points in the robot frame at `odometry` to out (until out is full). Returns
  // false when out could not take them all.
  bool append_in_robot_frame(const core::Pose2& odometry, core::IFixedVector<core::Vec2>& out) const;

  void clear() { points_.clear(); }
  std::size_t size() const { return points_.size(); }
  std::uint64_t dropped() const { return dropped_; }

 private:
  struct Remembered {
    core::Vec2 world;  // odometry frame
    core::TimePoint seen;
  };
  bool keep(const BlindMemoryParams& params, double half_fov_rad, const core::Pose2& odometry,
            core::TimePoint now, const Remembered& r) const;

  core::FixedVector<Remembered, kCapacity> points_;
  std::uint64_t dropped_ = 0;
};

}  // namespace robogame::motion
