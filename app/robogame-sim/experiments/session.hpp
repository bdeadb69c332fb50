#pragma once
// One session: the simulated world and the real Controller stepped together at the loop rate, faster than
// real time. Each tick the world delivers the devices' inputs (a scan every 100 ms, odometry, the cup
// switch), Controller::step computes the command, and the world moves the robot with it.
//
// The controller is the referee: a game is one the controller started and ended (Positive, Negative or
// Abandoned), and a session ends on the tick the controller ends its last planned game, that is after it
// has applied that game's last evaluation period to the case base (with or without a store). When the
// controller gives a game up while the person holds the ball, the session tells the world, whose player
// then puts the ball back. Both sides keep a ledger of their games, so tests can check that they agree.

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "app/robogame-sim/experiments/game_probe.hpp"
#include "app/robogame-sim/sim/player.hpp"
#include "app/robogame-sim/sim/world.hpp"
#include "firmware/controller/controller.hpp"

namespace robogame::sim {

struct SessionPlan {
  PlayerPreset preset = PlayerPreset::kImproving;
  int games = 10;
  double max_sim_s = 3600.0;  // simulated seconds before the session is cut short
  std::uint64_t seed = 1;
  cbr::PlayerId player_id = 1;  // the id the controller files the person's cases under
  // When set, the skill parts of game N (0-based) instead of the preset's.
  std::function<SkillParts(int)> parts_of_game;
};

// One game as the world saw it: the ball taken, then back in the cup (handed back, or put back after the
// robot gave up; still out when the session ended).
struct WorldGame {
  double taken_s = 0.0;
  double back_s = -1.0;  // -1 while the person holds the ball
  bool put_back = false;
};

// One game as the controller played it, from its GameStarted and GameEnded events.
struct ControllerGame {
  std::uint32_t id = 0;
  double started_s = 0.0;
  double ended_s = -1.0;  // -1 while under way
  game::Result result = game::Result::kNone;
  std::uint32_t periods = 0;
};

// What one tick looked like, for recorders and the live status line.
struct TickView {
  const World& world;
  const GameSnapshot& game;
  const controller::Outputs& out;
  const WorldEvents& events;
  int games_done = 0;            // games the controller has ended so far
  const controller::Inputs& in;  // what the controller was given on this tick
};

struct SessionResult {
  int games_done = 0;         // games the controller ended (any result)
  int games_positive = 0;     // of which the ball came back
  double sim_s = 0.0;         // simulated time
  double wall_s = 0.0;        // time it took
  double cpu_s = 0.0;         // processor time it took (one core)
  double speed_factor = 0.0;  // sim_s / cpu_s: how much faster than real time on one core
  std::uint64_t ticks = 0;
  std::uint64_t scans = 0;
  bool cut_short = false;               // the time limit ended it
  std::uint64_t stopped_ticks = 0;      // ticks on which the controller reported a stop reason
  std::uint64_t unexpected_switch = 0;  // cup edges the controller found out of place
  std::vector<WorldGame> world_games;
  std::vector<ControllerGame> controller_games;
};

// Where the two ledgers of a session disagree: a game one side has and the other has not, a controller
// game that began more than `max_lag_s` after the ball was taken (the cup's settle time and a tick), or a
// game the world ended with the ball handed back that the controller did not end Positive within max_lag_s
// (and the reverse). Returns one line per disagreement, empty when they agree; never fails.
std::vector<std::string> ledger_disagreements(const SessionResult& r, double max_lag_s);

class Session {
 public:
  // The world is built from the scene and params, seeded from plan.seed; the controller is the caller's
  // (it holds the case base the session trains). on_tick, when set, sees every tick.
  Session(const Scene& scene, const WorldParams& params, const SessionPlan& plan,
          controller::Controller& controller);

  // Runs to the end of the plan. Returns the result; never fails (a session that cannot complete its games
  // is cut short at max_sim_s and says so). adjust_inputs, when set, may change each tick's inputs before
  // the controller sees them (device faults, the operator naming a player).
  SessionResult run(const std::function<void(const TickView&)>& on_tick = {},
                    const std::function<void(controller::Inputs&)>& adjust_inputs = {});

  World& world() { return world_; }

 private:
  SessionPlan plan_;
  World world_;
  controller::Controller& controller_;
};

}  // namespace robogame::sim
