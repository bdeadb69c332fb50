#pragma once
// Scripted rooms with people for labelled laser recordings (docs/perception.md, "Synthetic recordings"):
// furniture as the laser sees it (chair and table legs, pillars, a cupboard), people walking with the
// simulator's gait between waypoints, stopping, turning, walking in a pair, straight at the laser, and the
// robot carrying the laser standing or driving slowly in a circle. Everything comes from one seeded
// generator, so a scenario is the same for a seed on every machine.
//
// People keep apart and off the furniture in a simple way: each step a walker tries headings around the
// one to its waypoint and takes the first whose next 0.3 and 0.6 m stay clear of walls, furniture
// footprints (a table's top, a chair's seat: the laser only sees their legs), the robot and other people;
// with none clear it waits, and after 4 s without progress it gives the waypoint up.

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "app/robogame-sim/world/gait.hpp"
#include "app/robogame-sim/world/random.hpp"
#include "app/robogame-sim/world/scene.hpp"
#include "firmware/core/pose2.hpp"

namespace robogame::sim {

enum class ScenarioKind {
  kLab,       // 3-4 people (one pair) wandering in a furnished room, standing robot
  kApproach,  // people one after another walking head-on to the laser from beyond its range and back
  kDriving,   // the lab with the robot driving a slow circle
  kEmpty,     // the lab's furniture, nobody
};

inline constexpr std::array<ScenarioKind, 4> kAllScenarios{ScenarioKind::kLab, ScenarioKind::kApproach,
                                                           ScenarioKind::kDriving, ScenarioKind::kEmpty};

// The scenario called `name` (lab, approach, driving, empty). Returns nullopt for any other name.
std::optional<ScenarioKind> scenario_from_name(std::string_view name);
// The scenario's name. Returns it.
std::string_view scenario_name(ScenarioKind kind);
// Whether the robot carrying the laser drives in the scenario (and odometry is recorded). Returns it.
inline bool scenario_robot_drives(ScenarioKind kind) {
  return kind == ScenarioKind::kDriving;
}

// A person's body centre (world frame) with the id its labels carry.
struct BodyTruth {
  int id = 0;
  core::Vec2 position;
};

class ScenarioWorld {
 public:
  ScenarioWorld(ScenarioKind kind, std::uint64_t seed);

  // Adds a person standing at `position` (world frame) facing `heading` for good, with the next id; for
  // tests that need a person at a known place. Returns the id.
  int add_standing_person(core::Vec2 position, double heading);

  // Advances people and robot by dt seconds (small: 0.02 s). Never fails.
  void step(double dt);

  // The furniture and walls at laser height (no people). Returns it.
  const Scene& scene() const { return scene_; }
  // Appends every present person's two leg circles (world frame) to circles. Never fails.
  void append_legs(std::vector<Circle>& circles) const;
  // Appends every present person's body centre. Never fails.
  void append_bodies(std::vector<BodyTruth>& bodies) const;

  core::Pose2 robot() const { return robot_; }
  bool robot_drives() const { return scenario_robot_drives(kind_); }
  double time() const { return time_; }

 private:
  // An axis-aligned footprint people walk around (a table's top, a chair's seat, a cupboard).
  struct Footprint {
    core::Vec2 min;
    core::Vec2 max;
  };
  // One leg of a walker's plan: walk to target, then stand for stand_s.
  struct Leg {
    core::Vec2 target;
    double stand_s = 0.0;
  };
  // A single person or a pair walking side by side (one centre, the two bodies beside it).
  struct Walker {
    core::Pose2 pose;
    double speed = 0.0;
    double preferred_speed = 1.0;
    std::vector<Leg> plan;  // front = next
    double stand_until = 0.0;
    double best_distance = 1e9;  // to the current target, for the give-up timer
    double last_progress = 0.0;  // time of the last 0.3 m of progress
    bool pair = false;
    bool present = true;
    std::array<int, 2> ids{};
    std::array<WalkingPerson, 2> bodies{WalkingPerson{}, WalkingPerson{}};
  };

  void build_lab();
  void build_approach_room();
  void add_walls();
  void add_chair(core::Vec2 centre);
  void add_table(core::Vec2 centre, double length, double width);
  void add_pillar(core::Vec2 centre, double radius);
  void add_cupboard(core::Vec2 min, core::Vec2 max);

  // Body offsets from a walker's centre along its left (one for a single person, two for a pair).
  std::span<const double> offsets(const Walker& w) const;
  // Distance from p to the nearest wall or furniture footprint. Returns it.
  double clearance(core::Vec2 p) const;
  // How far a walker's bodies reach sideways from its centre (0 for one person). Returns it.
  double reach(const Walker& w) const;
  // Steering: whether the walker's centre may head for `centre`, the walker as one disc keeping the full
  // gaps to walls, furniture, the robot and other walkers (or at least getting no closer). Returns it.
  bool may_head_to(const Walker& w, core::Vec2 centre) const;
  // Moving: whether each of the walker's bodies at `pose` stays outside the hard part of the gaps (or gets
  // no closer than now). Returns it.
  bool may_stand_at(const Walker& w, const core::Pose2& pose) const;
  // A free point for a walker: inside the room, away from furniture, 1.2-5 m from the laser. Returns it,
  // or nullopt when 100 tries found none.
  std::optional<core::Vec2> random_waypoint(const Walker& w);
  void refill_plan(Walker& w);
  void add_wanderer(bool pair);
  void spawn_approacher();
  void move_walker(Walker& w, double dt);
  void move_robot(double dt);
  core::Pose2 laser_pose() const;

  ScenarioKind kind_;
  Rng rng_;
  Scene scene_;
  std::vector<Footprint> footprints_;
  std::vector<Circle> pillars_;
  std::vector<Walker> walkers_;
  core::Pose2 robot_;
  core::Vec2 circle_centre_;  // the driving robot's circle
  double circle_angle_ = 0.0;
  double time_ = 0.0;
  double next_spawn_ = 0.0;  // approach: when the next person sets off
  int next_id_ = 1;
};

}  // namespace robogame::sim
