#pragma once
// One session: the simulated world and the real Controller stepped together at the loop rate, faster than
// real time. Each tick the world delivers the devices' inputs (a scan every 100 ms, odometry, the cup
// switch), Controller::step computes the command, and the world moves the robot with it. A session ends
// after a number of complete games (ball taken and handed back) or a time limit.

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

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
  // Simulated seconds run on after the last ball came back, so that the controller, which accepts the cup
  // level after its settle time, has ended the game too (play --db stores it as played, not abandoned).
  double linger_s = 0.0;
};

// What one tick looked like, for recorders and the live status line.
struct TickView {
  const World& world;
  const GameSnapshot& game;
  const controller::Outputs& out;
  const WorldEvents& events;
  int games_done = 0;
  const controller::Inputs& in;  // what the controller was given on this tick
};

struct SessionResult {
  int games_done = 0;         // complete games (ball handed back)
  double sim_s = 0.0;         // simulated time
  double wall_s = 0.0;        // time it took
  double cpu_s = 0.0;         // processor time it took (one core)
  double speed_factor = 0.0;  // sim_s / cpu_s: how much faster than real time on one core
  std::uint64_t ticks = 0;
  std::uint64_t scans = 0;
  bool cut_short = false;           // the time limit ended it
  std::uint64_t stopped_ticks = 0;  // ticks on which the controller reported a stop reason
};

class Session {
 public:
  // The world is built from the scene and params, seeded from plan.seed; the controller is the caller's
  // (it holds the case base the session trains). on_tick, when set, sees every tick.
  Session(const Scene& scene, const WorldParams& params, const SessionPlan& plan,
          controller::Controller& controller);

  // Runs to the end of the plan. Returns the result; never fails (a session that cannot complete its games
  // is cut short at max_sim_s and says so).
  SessionResult run(const std::function<void(const TickView&)>& on_tick = {});

  World& world() { return world_; }

 private:
  SessionPlan plan_;
  World world_;
  controller::Controller& controller_;
};

}  // namespace robogame::sim
