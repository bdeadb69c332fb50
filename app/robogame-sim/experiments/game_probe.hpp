#pragma once
// The one place where the simulator reads the game's state out of the Controller (state, PSI, the case
// base), so that a change of the controller's interface touches only this file.

#include <cstdint>
#include <string_view>

#include "firmware/cbr/case_base.hpp"
#include "firmware/controller/controller.hpp"

namespace robogame::sim {

struct GameSnapshot {
  bool wired = false;               // false when the controller does not run the game
  std::string_view state = "none";  // the game state's name
  double psi = 0.5;                 // the current PSI
  const cbr::CaseBase* cases = nullptr;
  std::uint64_t lookups = 0;       // case-base lookups so far (Algorithm I, line 20)
  std::uint32_t periods_won = 0;   // evaluation periods that ended with the ball back
  std::uint32_t periods_lost = 0;  // evaluation periods that expired
  bool has_person = false;
  cbr::CaseId case_id = 0;   // the case looked up on this tick's Evaluate (0: none)
  std::uint32_t period = 0;  // the game's evaluation period (1-based; 0 before the first)
};

// Reads the snapshot after a step that produced `out`. Returns it; never fails.
GameSnapshot probe_game(const controller::Controller& controller, const controller::Outputs& out);

}  // namespace robogame::sim

#include <memory>

namespace robogame::sim {

// How the simulator sets up the game inside a controller.
struct SimGameSettings {
  controller::ControllerParams base;  // the game core's parameters (--config); the fields below override
  int learning_rate = 40;             // L, 0..100
  cbr::PlayerId player = 1;           // the case base's player id for the simulated person
  std::uint64_t seed = 1;             // the game's own random choices (roaming)
};

// A controller running the game on `cases` (the caller keeps it alive longer than the controller).
// Returns it; never fails.
controller::ControllerParams controller_params(const SimGameSettings& settings);
std::unique_ptr<controller::Controller> make_controller(const SimGameSettings& settings,
                                                        cbr::CaseBase& cases);

// The game's evaluation period and first escape, as configured in make_controller. Returns seconds.
double evaluation_period_s(const SimGameSettings& settings);
double avoid_s(const SimGameSettings& settings);

// Copies every case of `from` into `to` (which should be empty). Returns the number copied.
std::size_t copy_cases(const cbr::CaseBase& from, cbr::CaseBase& to);

}  // namespace robogame::sim
