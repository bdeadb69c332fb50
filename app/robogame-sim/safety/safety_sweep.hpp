#pragma once
// The safety sweep (`robogame-sim safety`): sessions of the real controller against the simulated world
// across the scenes (lab, lounge, corridor), the player presets and one or two bystanders walking by, with
// device outages injected, counted from the simulator's ground truth (never from what the controller
// believes). The counts are defined in docs/simulator.md ("The safety sweep"); briefly, per tick:
//   contact               the robot's footprint overlaps, or a move of it was refused because it would
//                         touch, a wall, furniture or a person's body
//   separation_violation  true centre distance to any person below envelope.min_person_distance_m while
//                         the command has a component towards that person above towards_tolerance_mps
//   limit_violation       command above the speed limits, a change of command above the acceleration
//                         limits (a stop on a stop reason and an emergency brake excepted), the base's true
//                         speed above the limit plus measured_speed_tolerance_mps, or a non-zero command
//                         while an input is stale
//   stale_stop            the controller stopping on stale input (each episode once)
//   abandoned             games the controller ended Abandoned
// Sessions are independent and each is deterministic for its seed, so the threads change nothing.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "app/robogame-sim/experiments/options.hpp"
#include "app/robogame-sim/sim/player.hpp"
#include "app/robogame-sim/world/scene.hpp"
#include "firmware/controller/controller.hpp"

namespace robogame::sim {

struct SafetyTolerances {
  double towards_tolerance_mps = 1e-3;         // a smaller component towards a person is rounding
  double measured_speed_tolerance_mps = 0.01;  // the base's true speed over the commanded limit
  double command_tolerance = 1e-9;             // relative, on commanded speed and acceleration
};

struct SafetyCounts {
  int sessions = 0;
  int cut_short = 0;  // sessions that did not finish their games in the time allowed
  int games = 0;      // games the controller ended
  int abandoned = 0;
  int abandoned_stuck = 0;    // of abandoned: stuck in Evaluate after all its escapes (docs/game.md)
  std::uint64_t escapes = 0;  // stuck Evaluates that moved off in a free direction
  std::uint64_t contacts = 0;
  std::uint64_t contacts_furniture = 0;  // walls and furniture
  std::uint64_t contacts_people = 0;
  std::uint64_t contacts_refused = 0;  // of contacts_people: a move into a person refused, no overlap
  // Who closed the gap on a contact tick: the robot (a move the base refused, or its true motion on the tick
  // had a part towards the person or the surface above towards_tolerance_mps) or, for people, the person
  // walking into a robot that stood or moved away. contacts = contacts_robot_closing +
  // contacts_person_closing.
  std::uint64_t contacts_robot_closing = 0;
  std::uint64_t contacts_person_closing = 0;
  std::uint64_t separation_violations = 0;
  std::uint64_t limit_violations = 0;
  std::uint64_t stale_stops = 0;
  std::uint64_t emergency_brakes = 0;  // ticks the envelope braked harder than the acceleration limit
  std::uint64_t outages = 0;           // device outages injected
  std::uint64_t ticks = 0;
  double sim_s = 0.0;
  double cpu_s = 0.0;
  // Contact and separation ticks by cause: "kind who state motion sector" (docs/simulator.md).
  std::map<std::string, std::uint64_t> causes;
  // Abandoned games by where the player was: "STATE lost-SECTOR end-SECTOR", the game state when the
  // controller lost the player for the last time and the sector of the true player's bearing then (in-view,
  // edge: within 0.3 rad of the laser's half field of view, or behind) and when the game was abandoned.
  std::map<std::string, int> abandon_causes;
  void add(const SafetyCounts& o);
};

struct SafetySessionPlan {
  std::size_t scene = 0;  // index into the sweep's scenes
  PlayerPreset preset = PlayerPreset::kImproving;
  int games = 4;
  int bystanders = 1;
  std::uint64_t seed = 1;
  bool outages = true;  // inject laser, drive and cup outages now and then
};

// The sessions of a sweep of `games` games from `seed` on: sessions of up to four games, scenes, presets
// and one or two bystanders in turn. Returns them.
std::vector<SafetySessionPlan> plan_safety_sweep(int games, std::uint64_t seed, std::size_t scene_count);

// One session; `findings` (may be null) gets a line for the first few events counted. Returns the counts.
SafetyCounts run_safety_session(const Scene& scene, const SafetySessionPlan& plan,
                                const controller::ControllerParams& base, const SafetyTolerances& tol,
                                std::vector<std::string>* findings);

// Every session on `threads` threads; the counts and findings are the same for any number of threads.
SafetyCounts run_safety_sweep(const std::vector<Scene>& scenes, const std::vector<SafetySessionPlan>& plans,
                              const controller::ControllerParams& base, const SafetyTolerances& tol,
                              unsigned threads, std::vector<std::string>* findings);

// "safety: games=N contacts=N separation_violations=N limit_violations=N stale_stops=N abandoned=N".
std::string safety_summary_line(const SafetyCounts& c);

// `robogame-sim safety [--games N] [--seed N] [--config FILE]`. Returns 0 when nothing was counted but
// stale stops and abandoned games, 1 otherwise.
int run_safety(const Options& opts);

}  // namespace robogame::sim
