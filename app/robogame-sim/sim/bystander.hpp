#pragma once
// A person in the room who does not play: they walk from one random spot to the next at their own pace,
// pause there a moment, and walk on. They walk round a robot in their way at a personal distance, brake for
// one that comes into their way anyway (robot_gap_m) and do not walk
// into other people (the part of a step towards someone they touch is dropped, as the player's is), and one
// held up for a while picks another spot. The laser sees their legs like the player's; the robot's base bumps
// into their body.

#include <cstdint>
#include <span>

#include "app/robogame-sim/sim/person_body.hpp"
#include "app/robogame-sim/world/random.hpp"
#include "app/robogame-sim/world/scene.hpp"

namespace robogame::sim {

struct BystanderParams {
  double min_speed = 0.5;  // m/s, drawn per walk between these
  double max_speed = 1.0;
  double max_pause_s = 3.0;   // at each spot, drawn in [0, max_pause_s)
  double wall_clear_m = 0.5;  // spots keep this far from walls and furniture (body centre)
  double arrive_m = 0.2;      // a spot this close is reached
  double held_up_s = 2.0;
  double start_clear_m = 1.5;  // from the scene's robot and person starts
  // People walking by slow down for the robot they see ahead and stop this far from its rim (held up, they
  // pick another spot); the robot's envelope must still keep its own distance from them.
  double robot_gap_m = 0.25;
  // And a robot in their way they walk round, passing personal_gap_m from its rim (steer_around), seen
  // from look_ahead_m away; braking (robot_gap_m) is left for a robot that moves into their way.
  double personal_gap_m = 0.45;
  double look_ahead_m = 2.5;
};

class Bystander {
 public:
  Bystander(const BystanderParams& params, const PersonBodyParams& body, const Scene& scene,
            std::uint64_t seed);

  // One tick: walks towards the current spot, never into `robot` or the discs in `others` (people).
  // Returns nothing; never fails.
  void step(double dt, const Scene& scene, const Circle& robot, std::span<const Circle> others);

  const PersonBody& body() const { return body_; }
  PersonBody& body() { return body_; }

 private:
  void pick_spot(const Scene& scene);

  BystanderParams params_;
  Rng rng_;
  PersonBody body_;
  core::Vec2 spot_;
  double speed_ = 0.7;
  double pause_left_s_ = 0.0;
  double held_up_for_s_ = 0.0;
};

// A spot inside the room at least `clear_m` from every wall and obstacle, drawn from rng (the room's
// centre when none is found in 200 draws). Returns it.
core::Vec2 random_clear_spot(const Scene& scene, double clear_m, Rng& rng);

}  // namespace robogame::sim
