#include "app/robogame-sim/experiments/session.hpp"

#include <ctime>

namespace robogame::sim {

Session::Session(const Scene& scene, const WorldParams& params, const SessionPlan& plan,
                 controller::Controller& controller)
    : plan_(plan),
      world_(scene, params, parts_for_game(plan.preset, 0, plan.games), plan.seed),
      controller_(controller) {}

SessionResult Session::run(const std::function<void(const TickView&)>& on_tick) {
  SessionResult r;
  controller::Outputs out;
  const auto wall_start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  double linger_until = 0.0;
  while (r.games_done < plan_.games || world_.time_s() < linger_until) {
    if (world_.time_s() >= plan_.max_sim_s) {
      r.cut_short = true;
      break;
    }
    const WorldEvents ev = world_.step(out.command);
    controller::Inputs in = world_.inputs();
    in.player_id = plan_.player_id;
    if (in.new_scan != nullptr) {
      ++r.scans;
    }
    controller_.step(in, out);
    if (out.stop_reasons != controller::kStopNone) {
      ++r.stopped_ticks;
    }
    if (ev.ball_returned) {
      ++r.games_done;
      if (r.games_done == plan_.games) {
        linger_until = world_.time_s() + plan_.linger_s;
      }
      world_.player().set_parts(parts_for_game(plan_.preset, r.games_done, plan_.games));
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
