#include "app/robogame-sim/experiments/game_probe.hpp"

namespace robogame::sim {

GameSnapshot probe_game(const controller::Controller& controller) {
  (void)controller;
  // The controller does not run the game yet (firmware/controller/controller.cpp): nothing to read.
  return GameSnapshot{};
}

std::unique_ptr<controller::Controller> make_controller(const SimGameSettings& settings,
                                                        cbr::CaseBase& cases) {
  (void)settings;
  (void)cases;
  return std::make_unique<controller::Controller>(controller::ControllerParams{});
}

double evaluation_period_s(const SimGameSettings& settings) {
  (void)settings;
  return 20.0;
}

double avoid_s(const SimGameSettings& settings) {
  (void)settings;
  return 3.0;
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
