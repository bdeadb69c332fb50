#include "app/robogame-sim/experiments/game_probe.hpp"

#include "app/leg_model/leg_model_file.hpp"
#include "app/robogame-sim/world/laser_model.hpp"

namespace robogame::sim {

GameSnapshot probe_game(const controller::Controller& controller, const controller::Outputs& out) {
  GameSnapshot g;
  g.wired = true;
  g.state = game::to_string(out.telemetry.state);
  g.psi = out.telemetry.psi;
  g.cases = &controller.case_base();
  g.lookups = controller.case_base().counters().lookups;
  g.periods_won = static_cast<std::uint32_t>(controller.game().counters().periods_positive);
  g.periods_lost = static_cast<std::uint32_t>(controller.game().counters().periods_negative);
  g.has_person = out.telemetry.person_present;
  g.case_id = controller.game().current_case();
  g.period = controller.game().period();
  return g;
}

controller::ControllerParams controller_params(const SimGameSettings& settings) {
  controller::ControllerParams p = settings.base;
  p.game.learning_rate = settings.learning_rate;
  p.roam.seed = settings.seed;
  p.perception.laser_mount = LaserParams{}.mount;  // where the simulated laser sits on the robot
  if (p.perception.leg_model == nullptr) {
    p.perception.leg_model = &leg_model::builtin_leg_model();  // the shipped classifier, as on the robot
  }
  return p;
}

std::unique_ptr<controller::Controller> make_controller(const SimGameSettings& settings,
                                                        cbr::CaseBase& cases) {
  return std::make_unique<controller::Controller>(controller_params(settings), cases);
}

double evaluation_period_s(const SimGameSettings& settings) {
  return controller_params(settings).game.evaluation_period_s;
}

double avoid_s(const SimGameSettings& settings) {
  return controller_params(settings).game.avoid_duration_s;
}

std::size_t copy_cases(const cbr::CaseBase& from, cbr::CaseBase& to) {
  std::size_t n = 0;
  for (const cbr::Case& c : from.cases()) {
    if (to.load(c) == cbr::LoadStatus::kOk) {
      ++n;
    }
  }
  return n;
}

}  // namespace robogame::sim
