#pragma once
// The subcommands of robogame-sim. Each writes its data files (CSV/JSON) into opts.out, then draws its
// figures (PNG and SVG) with a script under scripts/, and prints the seed, progress and the speed factor.
// Each returns the process exit code: 0 done, 1 failed (message on stderr), 2 usage.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "app/robogame-sim/experiments/options.hpp"
#include "app/robogame-sim/experiments/session.hpp"
#include "app/robogame-sim/sim/scene.hpp"
#include "firmware/cbr/case_base.hpp"

namespace robogame::sim {

struct TrainResult {
  SessionResult session;
  double mean_psi = 0.5;
  std::size_t cases = 0;
  double sigma = 0.0;  // sample standard deviation of the cases' PSI (the paper's table 1)
};

// Plays `games` games of `preset` against a controller with learning rate L on `cases` (trained in place),
// seeded by `seed`, its other parameters from `base`; `on_tick` (may be empty) sees every tick. Returns the
// result; never fails (a session that cannot finish is cut short after four simulated hours and says so in
// session.cut_short).
// `player_id` is the id the controller files the person's cases under; `parts`, when set, are the player's
// skill parts in every game instead of the preset's (train --player-file).
TrainResult train_case_base(const Scene& scene, PlayerPreset preset, int games, std::uint64_t seed,
                            int learning_rate, cbr::CaseBase& cases,
                            const std::function<void(const TickView&)>& on_tick = {},
                            const controller::ControllerParams& base = controller::ControllerParams{},
                            cbr::PlayerId player_id = 1, const std::optional<SkillParts>& parts = {});

// Mean PSI of one person's cases; 0.5 when they have none.
double mean_psi_of(const cbr::CaseBase& cases, cbr::PlayerId player);
// The cases of `player`, in id order. Returns them.
std::vector<cbr::Case> cases_of(const cbr::CaseBase& cases, cbr::PlayerId player);

// Sample standard deviation of the cases' PSI. Returns 0 for fewer than two cases.
double stddev_psi(const cbr::CaseBase& cases);

int run_play(const Options& opts);
int run_train(const Options& opts);
int run_adapt(const Options& opts);
int run_trajectories(const Options& opts);
int run_learning_rate(const Options& opts);
int run_field(const Options& opts);
// The success curve: success per evaluation period with PSI held at 0, 0.25, 0.5, 0.75 and 1 for players of
// skill 0.1 to 0.9 (challenge.csv; docs/simulator.md, "Player models").
int run_challenge(const Options& opts);
// Flow, beyond the paper: players of skill 0.1 to 0.9 under the three PSI rules (docs/experiments.md).
int run_population(const Options& opts);
// Of per-game PSI values with the skill changed before game `change_at` (0-based): the games after the
// change until the moving average over `average` games crosses midway between the mean of the
// `level_games` games before the change and that of the last `level_games`. Returns -1 when the two levels
// differ by less than 0.05, there are too few games, the average never crosses, or (direction +1 for a
// skill that rose, -1 for one that fell; 0 takes either) the level moved against the change of skill.
int games_to_midway(const std::vector<double>& game_psi, int change_at, int level_games, int average,
                    int direction);
// Every experiment above into one folder (field at PSI 0 and 1, both trainings). Returns the first failure.
int run_all(const Options& opts);

}  // namespace robogame::sim
