// The paper's experiments in reduced size, through the whole pipeline (simulated laser -> real tracker ->
// real game and case base -> simulated robot), asserting their qualitative results.

#include <gtest/gtest.h>

#include <memory>

#include "app/robogame-sim/experiments/experiments.hpp"
#include "firmware/cbr/case_base.hpp"

namespace robogame::sim {
namespace {

using Cases = cbr::CaseBaseStorage<4096>;

// Section 4.1 / 5.1: a base trained by an unskilled player has a lower mean PSI than one trained by a
// skilled player (paper: 0.25 and 0.74).
TEST(SimExperiments, UnskilledBaseHasLowerMeanPsiThanSkilledBase) {
  auto unskilled = std::make_unique<Cases>();
  auto skilled = std::make_unique<Cases>();
  const TrainResult u = train_case_base(default_scene(), PlayerPreset::kUnskilled, 2, 3, 40, *unskilled);
  const TrainResult s = train_case_base(default_scene(), PlayerPreset::kSkilled, 3, 3, 40, *skilled);
  ASSERT_EQ(u.session.games_done, 2);
  ASSERT_EQ(s.session.games_done, 3);
  ASSERT_GT(u.cases, 0U);
  ASSERT_GT(s.cases, 0U);
  EXPECT_LT(u.mean_psi, 0.4);
  EXPECT_GT(s.mean_psi, 0.6);
  EXPECT_LT(u.mean_psi, s.mean_psi);
}

// Section 4.4 / 5.4: with the scripted schedule (first games need 4 periods, then 1), sigma is 0 at L = 0
// and grows with L.
TEST(SimExperiments, SigmaIsZeroWithoutLearningAndGrowsWithLearningRate) {
  double sigma[3] = {};
  const int rates[3] = {0, 40, 100};
  for (int i = 0; i < 3; ++i) {
    auto cases = std::make_unique<Cases>();
    const TrainResult r = train_case_base(default_scene(), PlayerPreset::kSchedule, 4, 11, rates[i], *cases);
    ASSERT_EQ(r.session.games_done, 4) << "L = " << rates[i];
    ASSERT_GT(r.cases, 5U);
    sigma[i] = r.sigma;
    if (rates[i] == 0) {
      for (const cbr::Case& c : cases->cases()) {
        EXPECT_FLOAT_EQ(c.psi, 0.5F);
      }
    }
  }
  EXPECT_EQ(sigma[0], 0.0);
  EXPECT_GT(sigma[1], 0.05);
  EXPECT_GT(sigma[2], sigma[1]);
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
