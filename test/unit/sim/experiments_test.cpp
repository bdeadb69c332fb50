// The paper's experiments in reduced size, through the whole pipeline (simulated laser -> real tracker ->
// real game and case base -> simulated robot), asserting their qualitative results.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "app/robogame-sim/experiments/experiments.hpp"
#include "firmware/cbr/case_base.hpp"

namespace robogame::sim {
namespace {

using Cases = cbr::CaseBaseStorage<4096>;

// Section 4.1 / 5.1: a base trained by an unskilled player has a lower mean PSI than one trained by a
// skilled player (paper: 0.25 and 0.74). Averaged over two seeds, like the learning-rate test below: one
// reduced closed-loop run of two games spreads over 0.15-0.72 from seed to seed (unskilled, seeds 1-6).
TEST(SimExperiments, UnskilledBaseHasLowerMeanPsiThanSkilledBase) {
  const std::uint64_t seeds[2] = {1, 2};
  double unskilled_psi = 0.0;
  double skilled_psi = 0.0;
  for (const std::uint64_t seed : seeds) {
    auto unskilled = std::make_unique<Cases>();
    auto skilled = std::make_unique<Cases>();
    const TrainResult u = train_case_base(default_scene(), PlayerPreset::kUnskilled, 4, seed, 40, *unskilled);
    const TrainResult s = train_case_base(default_scene(), PlayerPreset::kSkilled, 4, seed, 40, *skilled);
    ASSERT_EQ(u.session.games_done, 4) << "seed " << seed;
    ASSERT_EQ(s.session.games_done, 4) << "seed " << seed;
    ASSERT_GT(u.cases, 0U);
    ASSERT_GT(s.cases, 0U);
    std::printf("seed %llu: mean PSI unskilled %.3f, skilled %.3f\n", static_cast<unsigned long long>(seed),
                u.mean_psi, s.mean_psi);
    unskilled_psi += u.mean_psi / 2.0;
    skilled_psi += s.mean_psi / 2.0;
  }
  // Four games only, so not the full runs' 0.25 and 0.74 (a base starts at 0.5 and needs games to get
  // there), but their order with a margin. With the calibrated presets seeds 1 and 2 give 0.35 and 0.80
  // (four games, seeds 1-8: unskilled 0.20-0.59, mean 0.38; skilled 0.50-0.83, mean 0.76; two games
  // spread too widely: seeds 3 and 4 gave 0.53 unskilled).
  EXPECT_LT(unskilled_psi, 0.45);
  EXPECT_GT(skilled_psi, 0.65);
  EXPECT_GT(skilled_psi - unskilled_psi, 0.3);
  EXPECT_LT(unskilled_psi, skilled_psi);
}

// Section 4.4 / 5.4: with the scripted schedule (the first game needs 4 periods, the rest 1), sigma is 0
// at L = 0 and grows with L. Summed over two seeds so that no single closed-loop trajectory decides it,
// and checked where it does not depend on the trajectory at all: at L = 0 every case stays at 0.5, at
// L = 100 every case is 0, 0.5 or 1 (each update sets it to the outcome; a new case takes the current PSI).
TEST(SimExperiments, SigmaIsZeroWithoutLearningAndGrowsWithLearningRate) {
  const int rates[3] = {0, 20, 100};
  const std::uint64_t seeds[2] = {11, 12};
  double sigma[3] = {};
  for (int i = 0; i < 3; ++i) {
    std::uint32_t negative_periods = 0;
    for (const std::uint64_t seed : seeds) {
      auto cases = std::make_unique<Cases>();
      const TrainResult r =
          train_case_base(default_scene(), PlayerPreset::kSchedule, 5, seed, rates[i], *cases);
      ASSERT_EQ(r.session.games_done, 5) << "L = " << rates[i] << ", seed " << seed;
      ASSERT_GT(r.cases, 5U);
      for (const ControllerGame& g : r.session.controller_games) {
        negative_periods += g.periods > 0 ? g.periods - 1 : 0;
      }
      sigma[i] += r.sigma;
      for (const cbr::Case& c : cases->cases()) {
        if (rates[i] == 0) {
          EXPECT_FLOAT_EQ(c.psi, 0.5F);
        } else if (rates[i] == 100) {
          EXPECT_TRUE(c.psi == 0.0F || c.psi == 0.5F || c.psi == 1.0F) << c.psi;
        }
      }
    }
    // The schedule's first game failed periods before it succeeded (else there is nothing to spread).
    EXPECT_GE(negative_periods, 2U) << "L = " << rates[i];
  }
  const std::string sums = "sigma summed over the seeds: L = 0: " + std::to_string(sigma[0]) +
                           ", L = 20: " + std::to_string(sigma[1]) + ", L = 100: " + std::to_string(sigma[2]);
  std::printf("%s\n", sums.c_str());
  EXPECT_EQ(sigma[0], 0.0) << sums;
  EXPECT_GT(sigma[1], 0.05) << sums;
  EXPECT_GT(sigma[2], sigma[1] + 0.1) << sums;
}

// The whole pipeline is deterministic for a seed.
TEST(SimExperiments, SameSeedGivesTheSameCaseBase) {
  auto a = std::make_unique<Cases>();
  auto b = std::make_unique<Cases>();
  const TrainResult ra = train_case_base(default_scene(), PlayerPreset::kSkilled, 2, 5, 40, *a);
  const TrainResult rb = train_case_base(default_scene(), PlayerPreset::kSkilled, 2, 5, 40, *b);
  ASSERT_EQ(ra.cases, rb.cases);
  EXPECT_EQ(ra.session.ticks, rb.session.ticks);
  for (std::size_t i = 0; i < a->cases().size(); ++i) {
    EXPECT_EQ(a->cases()[i].x, b->cases()[i].x);
    EXPECT_EQ(a->cases()[i].psi, b->cases()[i].psi);
  }
}

// Section 4.2 with two person ids: a second person playing on a base trained by the first is filed under
// their own id, so retrieval by person id gives them cases of their own and leaves every case of the first
// person as it was (PSI, visits, position), however the second person plays.
TEST(SimExperiments, SecondPersonOnATrainedBaseLeavesTheFirstPersonsCasesUntouched) {
  auto cases = std::make_unique<Cases>();
  const TrainResult first = train_case_base(default_scene(), PlayerPreset::kUnskilled, 2, 3, 40, *cases, {},
                                            controller::ControllerParams{}, 1);
  ASSERT_EQ(first.session.games_done, 2);
  const std::vector<cbr::Case> before = cases_of(*cases, 1);
  ASSERT_FALSE(before.empty());
  const TrainResult second = train_case_base(default_scene(), PlayerPreset::kSkilled, 3, 1003, 40, *cases, {},
                                             controller::ControllerParams{}, 2);
  ASSERT_EQ(second.session.games_done, 3);
  const std::vector<cbr::Case> after = cases_of(*cases, 1);
  ASSERT_EQ(after.size(), before.size());
  for (std::size_t i = 0; i < before.size(); ++i) {
    EXPECT_EQ(after[i].id, before[i].id);
    EXPECT_EQ(after[i].psi, before[i].psi);
    EXPECT_EQ(after[i].visits, before[i].visits);
    EXPECT_EQ(after[i].x, before[i].x);
  }
  const std::vector<cbr::Case> own = cases_of(*cases, 2);
  EXPECT_FALSE(own.empty());
  EXPECT_EQ(own.size() + before.size(), cases->size());
  // Their cases learnt from their own periods: some moved away from the 0.5 they started at.
  EXPECT_TRUE(std::any_of(own.begin(), own.end(), [](const cbr::Case& c) { return c.visits > 0; }));
}

// The same person under one id on the same base does change the first person's cases (the paper's 4.2).
TEST(SimExperiments, SecondPlayerUnderTheSameIdAdaptsTheFirstPersonsCases) {
  auto cases = std::make_unique<Cases>();
  train_case_base(default_scene(), PlayerPreset::kUnskilled, 2, 3, 40, *cases);
  const std::vector<cbr::Case> before = cases_of(*cases, 1);
  train_case_base(default_scene(), PlayerPreset::kSkilled, 3, 1003, 40, *cases);
  const std::vector<cbr::Case> after = cases_of(*cases, 1);
  ASSERT_GE(after.size(), before.size());
  int changed = 0;
  for (std::size_t i = 0; i < before.size(); ++i) {
    changed += after[i].visits != before[i].visits ? 1 : 0;
  }
  EXPECT_GT(changed, 0);
}

TEST(SimExperiments, GamesToMidwayCountsGamesUntilTheMovingAverageCrosses) {
  // Five games at 0.2, then PSI climbing to 0.8: midway is 0.5; the 3-game average crosses it at the
  // third game after the change ((0.5 + 0.7 + 0.8) / 3 > 0.5, (0.2 + 0.5 + 0.7) / 3 < 0.5).
  const std::vector<double> rising = {0.2, 0.2, 0.2, 0.2, 0.2, 0.5, 0.7, 0.8, 0.8, 0.8, 0.8, 0.8};
  EXPECT_EQ(games_to_midway(rising, 5, 5, 3, 1), 3);
  EXPECT_EQ(games_to_midway(rising, 5, 5, 1, 1), 1);
  EXPECT_EQ(games_to_midway(rising, 5, 5, 3, 0), 3);
  std::vector<double> falling;
  for (const double v : rising)
    falling.push_back(1.0 - v);
  EXPECT_EQ(games_to_midway(falling, 5, 5, 3, -1), 3);
  // PSI that moved against the change of skill did not follow it: -1, unless either direction counts.
  EXPECT_EQ(games_to_midway(rising, 5, 5, 3, -1), -1);
  EXPECT_EQ(games_to_midway(falling, 5, 5, 3, 1), -1);
  EXPECT_EQ(games_to_midway(falling, 5, 5, 3, 0), 3);
  // No change of level, or too few games: -1.
  EXPECT_EQ(games_to_midway(std::vector<double>(12, 0.4), 5, 5, 3, 1), -1);
  EXPECT_EQ(games_to_midway(rising, 5, 8, 3, 1), -1);
}

// The comma-separated rows of a file, the header first.
std::vector<std::vector<std::string>> read_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> fields;
    std::istringstream fields_in(line);
    for (std::string f; std::getline(fields_in, f, ',');)
      fields.push_back(f);
    rows.push_back(fields);
  }
  return rows;
}

// train --player-file: the parts given replace the preset's in every game, so a base trained with the
// skilled parts under the unskilled preset is the skilled preset's base, case for case.
TEST(SimExperiments, TrainingWithGivenPartsPlaysThosePartsInsteadOfThePresets) {
  auto given = std::make_unique<Cases>();
  auto skilled = std::make_unique<Cases>();
  auto unskilled = std::make_unique<Cases>();
  const TrainResult g = train_case_base(default_scene(), PlayerPreset::kUnskilled, 2, 5, 40, *given, {},
                                        controller::ControllerParams{}, 1, skilled_parts());
  const TrainResult s = train_case_base(default_scene(), PlayerPreset::kSkilled, 2, 5, 40, *skilled);
  const TrainResult u = train_case_base(default_scene(), PlayerPreset::kUnskilled, 2, 5, 40, *unskilled);
  ASSERT_EQ(g.session.games_done, 2);
  ASSERT_EQ(g.cases, s.cases);
  EXPECT_EQ(g.session.ticks, s.session.ticks);
  for (std::size_t i = 0; i < g.cases; ++i) {
    EXPECT_EQ(given->cases()[i].x, skilled->cases()[i].x);
    EXPECT_EQ(given->cases()[i].psi, skilled->cases()[i].psi);
  }
  EXPECT_NE(g.session.ticks, u.session.ticks);
}

// `robogame-sim population` reduced to its smallest run: two players (skill 0.1 and 0.9), 5 games at their
// skill and 5 after the change, under the three rules. The files have one row per player and rule and one
// per game, and the game adapts to skill: the skilled player's games are harder (higher PSI) under each rule.
TEST(SimExperiments, PopulationWritesOneRowPerPlayerAndRuleAndHarderGamesForTheSkilled) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "sim_population";
  std::filesystem::remove_all(dir);
  Options o;
  o.command = "population";
  o.out = dir.string();
  o.seed = 1;
  o.scale = 0.1;
  o.quiet = true;
  o.no_figures = true;
  ASSERT_EQ(run_population(o), 0);

  const auto players = read_csv(dir / "population.csv");
  ASSERT_EQ(players.size(), 7U);
  EXPECT_EQ(players[0], (std::vector<std::string>{"player", "skill", "rule", "success_rate",
                                                  "games_to_midway", "sigma"}));
  std::map<std::string, double> success;  // by rule and player
  for (std::size_t i = 1; i < players.size(); ++i) {
    const auto& row = players[i];
    ASSERT_EQ(row.size(), 6U) << "row " << i;
    EXPECT_EQ(row[0], i % 2 == 1 ? "1" : "2");
    EXPECT_DOUBLE_EQ(std::stod(row[1]), i % 2 == 1 ? 0.1 : 0.9);
    EXPECT_EQ(row[2], i <= 2 ? "paper" : i <= 4 ? "success_band" : "adaptive_rate");
    const double rate = std::stod(row[3]);
    EXPECT_GE(rate, 0.0);
    EXPECT_LE(rate, 1.0);
    const int midway = std::stoi(row[4]);
    EXPECT_TRUE(midway == -1 || (midway >= 1 && midway <= 5)) << midway;
    EXPECT_GE(std::stod(row[5]), 0.0);
    success[row[2] + row[0]] = rate;
  }
  EXPECT_GE(success["paper2"], success["paper1"]);

  const auto games = read_csv(dir / "population_games.csv");
  ASSERT_EQ(games.size(), 1U + 3U * 2U * 10U);
  EXPECT_EQ(games[0], (std::vector<std::string>{"player", "skill", "rule", "game", "skill_played",
                                                "periods_won", "periods_lost", "mean_psi"}));
  std::map<std::string, double> psi_at_own_skill;  // mean over games 1-5, by rule and player
  std::map<std::string, int> won;                  // periods of games 3-5, by rule and player
  std::map<std::string, int> played;
  for (std::size_t i = 1; i < games.size(); ++i) {
    const auto& row = games[i];
    ASSERT_EQ(row.size(), 8U) << "row " << i;
    const std::string key = row[2] + row[0];
    const int game = std::stoi(row[3]);
    // After game 5 both players' skill moves by 0.4 to the middle: 0.1 -> 0.5, 0.9 -> 0.5.
    EXPECT_DOUBLE_EQ(std::stod(row[4]), game <= 5 ? std::stod(row[1]) : 0.5) << "row " << i;
    if (game <= 5) {
      psi_at_own_skill[key] += std::stod(row[7]) / 5.0;
    }
    if (game >= 3 && game <= 5) {
      won[key] += std::stoi(row[5]);
      played[key] += std::stoi(row[5]) + std::stoi(row[6]);
    }
  }
  // The success rate is the share of periods won in the second half of the games at the player's skill.
  for (const auto& [key, rate] : success) {
    ASSERT_GT(played[key], 0) << key;
    EXPECT_NEAR(rate, static_cast<double>(won[key]) / played[key], 1e-5) << key;
  }
  // Seed 1 gave 0.35 and 0.53 (paper), 0.30 and 0.51 (success_band), 0.26 and 0.56 (adaptive_rate) with
  // the effort model (release build; before it 0.31 and 0.70, 0.39 and 0.53, 0.30 and 0.66): the band
  // rule's small steps move PSI less in five games.
  EXPECT_GT(psi_at_own_skill["paper2"], psi_at_own_skill["paper1"] + 0.1);
  EXPECT_GT(psi_at_own_skill["success_band2"], psi_at_own_skill["success_band1"]);
  EXPECT_GT(psi_at_own_skill["adaptive_rate2"], psi_at_own_skill["adaptive_rate1"] + 0.1);
  std::filesystem::remove_all(dir);
}

// The scripted hand-back time is the schedule's only (section 4.4: no spread, nothing drawn); the presets
// need none, their periods are decided by the effort against the robot's distance (player_test.cpp).
TEST(SimPlayers, OnlyTheScheduleScriptsTheHandBackTime) {
  EXPECT_EQ(unskilled_parts().periods_needed, 0.0);
  EXPECT_EQ(skilled_parts().periods_needed, 0.0);
  PlayerModel scripted(parts_for_game(PlayerPreset::kSchedule, 0, 50), 7);
  for (int g = 0; g < 10; ++g) {
    scripted.on_ball_taken(10.0 * g);
    EXPECT_DOUBLE_EQ(scripted.periods_needed_this_game(), 3.5);
  }
  EXPECT_EQ(parts_for_game(PlayerPreset::kSchedule, 0, 50).effort_m, kUnlimitedEffortM);
}

// robogame-sim challenge: one row per skill and held PSI; a game has at most one period won (its last; a
// game given up after losing the player has none); and the far robot (PSI 1) is harder than the near one
// (PSI 0).
TEST(SimExperiments, ChallengeHoldsPsiAndTheFarRobotIsHarder) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "sim_challenge";
  std::filesystem::remove_all(dir);
  Options o;
  o.command = "challenge";
  o.out = dir.string();
  o.seed = 1;
  o.scale = 0.1;  // skills 0.1 and 0.9
  o.games = 1;
  o.quiet = true;
  ASSERT_EQ(run_challenge(o), 0);
  const auto rows = read_csv(dir / "challenge.csv");
  ASSERT_EQ(rows.size(), 1U + 2U * 5U);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"skill", "psi", "periods_won", "periods_lost", "success_rate",
                                               "mean_distance_m", "games"}));
  std::map<std::string, int> won;
  std::map<std::string, int> played;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto& row = rows[i];
    ASSERT_EQ(row.size(), 7U);
    EXPECT_LE(std::stoi(row[2]), std::stoi(row[6])) << "row " << i;
    won[row[1]] += std::stoi(row[2]);
    played[row[1]] += std::stoi(row[2]) + std::stoi(row[3]);
  }
  ASSERT_GT(played["0"], 0);
  ASSERT_GT(played["1"], 0);
  EXPECT_GT(static_cast<double>(won["0"]) / played["0"], static_cast<double>(won["1"]) / played["1"]);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace robogame::sim
