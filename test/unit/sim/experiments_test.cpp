// The paper's experiments in reduced size, through the whole pipeline (simulated laser -> real tracker ->
// real game and case base -> simulated robot), asserting their qualitative results.

#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <string>

#include "app/robogame-sim/experiments/experiments.hpp"
#include "firmware/cbr/case_base.hpp"

namespace robogame::sim {
namespace {

using Cases = cbr::CaseBaseStorage<4096>;

// Section 4.1 / 5.1: a base trained by an unskilled player has a lower mean PSI than one trained by a
// skilled player (paper: 0.25 and 0.74). Averaged over two seeds, like the learning-rate test below: one
// reduced closed-loop run of two games spreads over 0.15-0.40 from seed to seed (unskilled, seeds 1-6).
TEST(SimExperiments, UnskilledBaseHasLowerMeanPsiThanSkilledBase) {
  const std::uint64_t seeds[2] = {3, 4};
  double unskilled_psi = 0.0;
  double skilled_psi = 0.0;
  for (const std::uint64_t seed : seeds) {
    auto unskilled = std::make_unique<Cases>();
    auto skilled = std::make_unique<Cases>();
    const TrainResult u = train_case_base(default_scene(), PlayerPreset::kUnskilled, 2, seed, 40, *unskilled);
    const TrainResult s = train_case_base(default_scene(), PlayerPreset::kSkilled, 3, seed, 40, *skilled);
    ASSERT_EQ(u.session.games_done, 2) << "seed " << seed;
    ASSERT_EQ(s.session.games_done, 3) << "seed " << seed;
    ASSERT_GT(u.cases, 0U);
    ASSERT_GT(s.cases, 0U);
    std::printf("seed %llu: mean PSI unskilled %.3f, skilled %.3f\n", static_cast<unsigned long long>(seed),
                u.mean_psi, s.mean_psi);
    unskilled_psi += u.mean_psi / 2.0;
    skilled_psi += s.mean_psi / 2.0;
  }
  EXPECT_LT(unskilled_psi, 0.4);
  EXPECT_GT(skilled_psi, 0.6);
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

}  // namespace
}  // namespace robogame::sim
