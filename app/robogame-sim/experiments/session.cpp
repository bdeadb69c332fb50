#include "app/robogame-sim/experiments/session.hpp"

#include <algorithm>
#include <cstdio>
#include <ctime>

namespace robogame::sim {
namespace {

SkillParts parts_of(const SessionPlan& plan, int game) {
  return plan.parts_of_game ? plan.parts_of_game(game) : parts_for_game(plan.preset, game, plan.games);
}

}  // namespace

Session::Session(const Scene& scene, const WorldParams& params, const SessionPlan& plan,
                 controller::Controller& controller)
    : plan_(plan), world_(scene, params, parts_of(plan, 0), plan.seed), controller_(controller) {}

namespace {

// Folds this tick's hand-overs and controller events into the ledgers. Returns the number of games the
// controller ended on this tick.
int keep_ledgers(const WorldEvents& ev, double t, const controller::Outputs& out, SessionResult& r) {
  if (ev.ball_taken) {
    r.world_games.push_back(WorldGame{t, -1.0, false});
  }
  if (ev.ball_returned && !r.world_games.empty() && r.world_games.back().back_s < 0.0) {
    r.world_games.back().back_s = t;
    r.world_games.back().put_back = ev.put_back;
  }
  int ended = 0;
  for (const game::GameEvent& e : out.events) {
    if (e.kind == game::EventKind::kGameStarted) {
      r.controller_games.push_back(ControllerGame{e.game_id, t, -1.0, game::Result::kNone, 0});
    } else if (e.kind == game::EventKind::kGameEnded && !r.controller_games.empty()) {
      ControllerGame& g = r.controller_games.back();
      g.ended_s = t;
      g.result = e.result;
      g.periods = e.count;
      ++ended;
      ++r.games_done;
      if (e.result == game::Result::kPositive) {
        ++r.games_positive;
      }
    } else if (e.kind == game::EventKind::kUnexpectedSwitch) {
      ++r.unexpected_switch;
    }
  }
  return ended;
}

}  // namespace

std::vector<std::string> ledger_disagreements(const SessionResult& r, double max_lag_s) {
  std::vector<std::string> out;
  char line[160];
  const std::size_t n = std::max(r.world_games.size(), r.controller_games.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (i >= r.world_games.size() || i >= r.controller_games.size()) {
      std::snprintf(line, sizeof line, "game %zu: only the %s has it", i + 1,
                    i >= r.world_games.size() ? "controller" : "world");
      out.emplace_back(line);
      continue;
    }
    const WorldGame& w = r.world_games[i];
    const ControllerGame& c = r.controller_games[i];
    const double start_lag = c.started_s - w.taken_s;
    if (start_lag < 0.0 || start_lag > max_lag_s) {
      std::snprintf(line, sizeof line, "game %zu: ball taken at %.2f s, controller game began at %.2f s",
                    i + 1, w.taken_s, c.started_s);
      out.emplace_back(line);
    }
    const bool handed_back = w.back_s >= 0.0 && !w.put_back;
    const bool positive = c.result == game::Result::kPositive;
    if (handed_back != positive || (positive && (c.ended_s < w.back_s || c.ended_s - w.back_s > max_lag_s))) {
      std::snprintf(line, sizeof line, "game %zu: world %s at %.2f s, controller %s at %.2f s", i + 1,
                    handed_back ? "handed back" : (w.put_back ? "put back" : "still out"), w.back_s,
                    game::to_string(c.result), c.ended_s);
      out.emplace_back(line);
    }
  }
  return out;
}

SessionResult Session::run(const std::function<void(const TickView&)>& on_tick,
                           const std::function<void(controller::Inputs&)>& adjust_inputs) {
  SessionResult r;
  controller::Outputs out;
  const auto wall_start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  while (r.games_done < plan_.games) {
    if (world_.time_s() >= plan_.max_sim_s) {
      r.cut_short = true;
      break;
    }
    const WorldEvents ev = world_.step(out.command);
    controller::Inputs in = world_.inputs();
    in.player_id = plan_.player_id;
    if (adjust_inputs) {
      adjust_inputs(in);
    }
    if (in.new_scan != nullptr) {
      ++r.scans;
    }
    controller_.step(in, out);
    if (out.stop_reasons != controller::kStopNone) {
      ++r.stopped_ticks;
    }
    if (keep_ledgers(ev, world_.time_s(), out, r) > 0) {
      const ControllerGame& ended = r.controller_games.back();
      if (ended.result != game::Result::kPositive) {
        world_.robot_ended_game();  // the robot walks off: the player puts the ball back
      }
      world_.player().set_parts(parts_of(plan_, r.games_done));
    }
    if (on_tick) {
      const GameSnapshot game = probe_game(controller_, out);
      on_tick(TickView{world_, game, out, ev, r.games_done, in});
    }
  }
  r.ticks = world_.ticks();
  r.sim_s = world_.time_s();
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  r.cpu_s = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  // CPU time of this single-threaded process: the factor on one core, whatever else the machine runs.
  r.speed_factor = r.cpu_s > 0.0 ? r.sim_s / r.cpu_s : 0.0;
  return r;
}

}  // namespace robogame::sim
