#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "firmware/core/angles.hpp"
#include "firmware/game/game.hpp"
#include "firmware/motion/envelope.hpp"

namespace robogame::game {
namespace {

constexpr double kTick = 0.02;

class GameTest : public ::testing::Test {
 protected:
  void make(const GameParams& p = GameParams{}) {
    params = p;
    cases = std::make_unique<cbr::CaseBaseStorage<1024>>();
    game = std::make_unique<Game>(params, field::FieldParams{}, motion::RoamParams{}, *cases);
  }
  void SetUp() override { make(); }

  // Steps n ticks with the given world; records every event.
  core::Twist2 run(int n) {
    core::Twist2 last;
    for (int i = 0; i < n; ++i) {
      GameInputs in;
      in.now = core::time_from_ns(ticks * 20'000'000) + core::from_seconds(100.0);
      in.person_present = person_present;
      in.person = person;
      in.player_id = player_id;
      in.cup_valid = cup_valid;
      in.ball_in_cup = ball;
      in.held = held;
      in.motion_refused = motion_refused;
      in.obstacles = obstacles;
      EventList list;
      last = game->step(in, list);
      for (const GameEvent& e : list) {
        events.push_back(e);
      }
      ++ticks;
    }
    return last;
  }
  // The time of the latest step.
  core::TimePoint last_now() const {
    return core::time_from_ns((ticks - 1) * 20'000'000) + core::from_seconds(100.0);
  }
  // Held for s seconds: every step returns zero and adds no event.
  void hold_s(double s) {
    held = true;
    const std::size_t before = events.size();
    for (int i = 0; i < static_cast<int>(seconds(s) + 0.5); ++i) {
      EXPECT_EQ(run(1), core::Twist2{});
    }
    EXPECT_EQ(events.size(), before);
    held = false;
  }
  double seconds(double s) { return s / kTick; }
  void run_s(double s) { run(static_cast<int>(seconds(s) + 0.5)); }

  std::vector<GameEvent> take(EventKind kind) const {
    std::vector<GameEvent> out;
    for (const GameEvent& e : events) {
      if (e.kind == kind) {
        out.push_back(e);
      }
    }
    return out;
  }
  // Every case of the base (the person stood still: the cases of one spot) has this PSI.
  void expect_every_case_psi(float psi) const {
    ASSERT_GT(cases->size(), 0U);
    for (const cbr::Case& c : cases->cases()) {
      EXPECT_NEAR(c.psi, psi, 1e-5F);
    }
  }
  std::vector<std::pair<State, State>> transitions() const {
    std::vector<std::pair<State, State>> out;
    for (const GameEvent& e : take(EventKind::kStateChanged)) {
      out.emplace_back(e.from, e.to);
    }
    return out;
  }

  // Evaluate with a learnt PSI of 1 for the person 1.2 m ahead: the field backs the robot away, into a wall
  // 0.45 m behind it (robot frame) that the envelope stops it at: every wanted motion is refused.
  void backing_into_a_wall() {
    person = {1.2, 0.0, core::kPi};
    ASSERT_EQ(cases->load({.id = 1, .player = 3, .x = 1.2F, .y = 0.0F, .heading = 3.14F, .psi = 1.0F}),
              cbr::LoadStatus::kOk);
    reach_evaluate();
    for (int i = -25; i <= 25; ++i) {
      obstacles.push_back({-0.45, 0.04 * i});
    }
    motion_refused = true;
  }

  // Roam -> Approach with a person 1.5 m ahead facing the robot and the ball in the cup.
  void reach_approach() {
    person_present = true;
    ball = true;
    run_s(1.0);
    ASSERT_EQ(game->state(), State::kApproach);
  }
  // ... -> the ball is picked up -> Avoid -> Evaluate.
  void reach_evaluate() {
    reach_approach();
    ball = false;
    run_s(0.2);
    ASSERT_EQ(game->state(), State::kAvoid);
    run_s(3.0);
    ASSERT_EQ(game->state(), State::kEvaluate);
  }

  GameParams params;
  std::unique_ptr<cbr::CaseBaseStorage<1024>> cases;
  std::unique_ptr<Game> game;
  std::vector<GameEvent> events;
  std::int64_t ticks = 0;
  bool person_present = false;
  core::Pose2 person{1.5, 0.0, core::kPi};
  bool cup_valid = true;
  bool ball = true;
  bool held = false;
  bool motion_refused = false;
  std::vector<core::Vec2> obstacles;
  cbr::PlayerId player_id = 3;
};

TEST_F(GameTest, RoamsUntilAPersonIsConfirmedAndTheBallIsInTheCup) {
  ball = false;  // starts without the ball: nothing to offer
  run_s(2.0);
  EXPECT_EQ(game->state(), State::kRoam);
  person_present = true;
  run_s(1.0);  // confirmed, but no ball
  EXPECT_EQ(game->state(), State::kRoam);
  ball = true;
  run_s(0.2);
  EXPECT_EQ(game->state(), State::kApproach);
  EXPECT_EQ(transitions(), (std::vector<std::pair<State, State>>{{State::kRoam, State::kApproach}}));
}

TEST_F(GameTest, APersonMustBeSeenForTheConfirmTime) {
  run_s(1.0);
  person_present = true;
  run_s(0.3);  // shorter than person_confirm_s
  EXPECT_EQ(game->state(), State::kRoam);
  person_present = false;
  run(1);
  person_present = true;
  run_s(0.3);  // the gap restarted the confirmation
  EXPECT_EQ(game->state(), State::kRoam);
  run_s(0.3);
  EXPECT_EQ(game->state(), State::kApproach);
}

TEST_F(GameTest, PersonTooFarIsNotApproached) {
  person = {5.0, 0.0, core::kPi};
  person_present = true;
  run_s(2.0);
  EXPECT_EQ(game->state(), State::kRoam);
}

TEST_F(GameTest, ApproachHeadsForThePointInFrontOfThePersonFacingThem) {
  reach_approach();
  const core::Twist2 v = run(1);
  // The person is 1.5 m ahead facing the robot: the waiting point is 0.7 m in front of them, 0.8 m ahead.
  EXPECT_GT(v.vx, 0.0);
  EXPECT_NEAR(v.vy, 0.0, 1e-9);
  person = {0.0, 1.5, 0.0};  // beside the robot, looking the same way: go to their side, turn to them
  const core::Twist2 w = run(1);
  EXPECT_GT(w.omega, 0.0);
}

TEST_F(GameTest, AWholePositiveGame) {
  reach_evaluate();
  EXPECT_EQ(game->period(), 1U);
  EXPECT_EQ(take(EventKind::kGameStarted).size(), 1U);
  run_s(5.0);
  const std::size_t visited = cases->visited_count();
  ASSERT_GE(visited, 1U);
  ball = true;
  run_s(0.2);
  EXPECT_EQ(game->state(), State::kAvoid);
  EXPECT_TRUE(game->avoid_ends_game());
  const auto periods = take(EventKind::kPeriodEnded);
  ASSERT_EQ(periods.size(), 1U);
  EXPECT_EQ(periods[0].result, Result::kPositive);
  EXPECT_EQ(periods[0].count, visited);
  const auto ended = take(EventKind::kGameEnded);
  ASSERT_EQ(ended.size(), 1U);
  EXPECT_EQ(ended[0].result, Result::kPositive);
  EXPECT_EQ(ended[0].count, 1U);
  EXPECT_EQ(take(EventKind::kCasesChanged).size(), 1U);
  // Every visited case went from 0.5 to 0.5 + 0.4 * 0.5.
  for (const cbr::Case& c : cases->cases()) {
    EXPECT_FLOAT_EQ(c.psi, 0.7F);
    EXPECT_EQ(c.player, 3U);
  }
  run_s(3.0);
  EXPECT_EQ(game->state(), State::kRoam);
  EXPECT_EQ(transitions(), (std::vector<std::pair<State, State>>{{State::kRoam, State::kApproach},
                                                                 {State::kApproach, State::kAvoid},
                                                                 {State::kAvoid, State::kEvaluate},
                                                                 {State::kEvaluate, State::kAvoid},
                                                                 {State::kAvoid, State::kRoam}}));
  EXPECT_EQ(game->counters().games_positive, 1U);
  EXPECT_EQ(game->counters().events_dropped, 0U);
}

TEST_F(GameTest, ExpiredPeriodIsNegativeAndTheNextPeriodStartsAtInitialPsi) {
  reach_evaluate();
  run_s(20.0);
  const auto periods = take(EventKind::kPeriodEnded);
  ASSERT_EQ(periods.size(), 1U);
  EXPECT_EQ(periods[0].result, Result::kNegative);
  EXPECT_EQ(game->state(), State::kEvaluate);
  EXPECT_EQ(game->period(), 2U);
  for (const cbr::Case& c : cases->cases()) {
    EXPECT_FLOAT_EQ(c.psi, 0.3F);
  }
  // The person has not moved: the same case is retrieved, so PSI is now the learnt 0.3.
  run(1);
  EXPECT_FLOAT_EQ(game->psi(), 0.3F);
  ball = true;
  run_s(0.2);
  const auto after = take(EventKind::kPeriodEnded);
  ASSERT_EQ(after.size(), 2U);
  EXPECT_EQ(after[1].result, Result::kPositive);
  EXPECT_EQ(after[1].period, 2U);
  for (const cbr::Case& c : cases->cases()) {
    EXPECT_FLOAT_EQ(c.psi, static_cast<float>(0.3F + 0.4 * (1.0 - 0.3F)));
  }
  EXPECT_EQ(take(EventKind::kGameEnded)[0].count, 2U);
}

// The second PSI rule with a fixed step (grow = shrink = 1): a period moves the visited cases by step
// (T - band middle), whatever the player's recent success rate; the learning rate plays no part.
TEST_F(GameTest, SuccessBandRuleMovesPsiTowardTheBandsMiddle) {
  GameParams p;
  p.psi_rule = PsiRule::kSuccessBand;
  p.success_band_low = 0.4F;
  p.success_band_high = 0.8F;
  p.success_band_step = 0.1F;
  p.success_band_step_max = 0.1F;
  p.success_band_grow = 1.0F;
  p.success_band_shrink = 1.0F;
  p.learning_rate = 100;  // would set every case to 0 after a lost period under the paper's rule
  make(p);
  reach_evaluate();
  EXPECT_FLOAT_EQ(game->recent_success(), 0.6F);  // starts at the band's middle
  run_s(20.0);
  ASSERT_EQ(take(EventKind::kPeriodEnded).size(), 1U);
  ASSERT_GT(cases->size(), 0U);
  for (const cbr::Case& c : cases->cases()) {
    EXPECT_FLOAT_EQ(c.psi, 0.5F - 0.1F * 0.6F);
  }
  EXPECT_FLOAT_EQ(game->recent_success(), 0.6F + 0.2F * (0.0F - 0.6F));  // 0.48
  run_s(20.0);                                                           // lost again
  const float after_two = 0.5F - 0.06F - 0.06F;
  for (const cbr::Case& c : cases->cases()) {
    EXPECT_FLOAT_EQ(c.psi, after_two);
  }
  EXPECT_LT(game->recent_success(), 0.4F);  // below the band, but the step cannot grow
  ball = true;
  run_s(0.2);
  ASSERT_EQ(take(EventKind::kPeriodEnded).back().result, Result::kPositive);
  for (const cbr::Case& c : cases->cases()) {
    EXPECT_FLOAT_EQ(c.psi, after_two + 0.1F * 0.4F);
  }
  EXPECT_FLOAT_EQ(game->success_step(), 0.1F);
}

// The step of the band rule grows while the player's recent success rate stays outside the band, never
// beyond its cap, shrinks inside it, never below the smallest step, lasts from one game to the player's next
// and starts again for another player.
TEST_F(GameTest, SuccessBandStepGrowsOutsideTheBandShrinksInsideAndIsEachPlayersOwn) {
  GameParams p;
  p.psi_rule = PsiRule::kSuccessBand;
  p.success_band_low = 0.4F;
  p.success_band_high = 0.8F;
  p.success_band_step = 0.05F;
  p.success_band_step_max = 0.15F;
  p.success_band_grow = 2.0F;
  p.success_band_shrink = 0.5F;
  p.recent_average_weight = 0.5F;
  p.rest_after_game_s = 0.0;
  make(p);
  reach_evaluate();
  EXPECT_FLOAT_EQ(game->success_step(), 0.05F);
  // Lost: the recent rate 0.6 -> 0.3, outside the band, so the step doubles before it is applied.
  run_s(20.0);
  EXPECT_FLOAT_EQ(game->recent_success(), 0.3F);
  EXPECT_FLOAT_EQ(game->success_step(), 0.1F);
  expect_every_case_psi(0.5F - 0.1F * 0.6F);  // 0.44
  // Lost twice more: 0.15 and 0.075, the step 0.2 and 0.4 were it not capped at 0.15.
  run_s(20.0);
  EXPECT_FLOAT_EQ(game->success_step(), 0.15F);
  expect_every_case_psi(0.44F - 0.15F * 0.6F);  // 0.35
  run_s(20.0);
  EXPECT_FLOAT_EQ(game->success_step(), 0.15F);
  expect_every_case_psi(0.35F - 0.15F * 0.6F);  // 0.26
  // Won: 0.075 -> 0.5375, inside the band, so the step halves to 0.075 and raises PSI by 0.075 * 0.4.
  ball = true;
  run_s(0.2);
  ASSERT_EQ(take(EventKind::kGameEnded).size(), 1U);
  EXPECT_FLOAT_EQ(game->success_step(), 0.075F);
  expect_every_case_psi(0.26F + 0.075F * 0.4F);  // 0.29
  // The same player's next game: the step and the recent rate go on.
  run_s(3.5);  // Avoid after the ball came back, then Roam
  reach_evaluate();
  EXPECT_FLOAT_EQ(game->success_step(), 0.075F);
  EXPECT_FLOAT_EQ(game->recent_success(), 0.5375F);
  // Won again: 0.76875, still inside, the step halves to 0.0375 and stops at the smallest, 0.05.
  ball = true;
  run_s(0.2);
  EXPECT_FLOAT_EQ(game->success_step(), 0.05F);
  expect_every_case_psi(0.29F + 0.05F * 0.4F);
  // Another player starts from the smallest step and the band's middle.
  run_s(3.5);
  player_id = 4;
  reach_evaluate();
  EXPECT_FLOAT_EQ(game->success_step(), 0.05F);
  EXPECT_FLOAT_EQ(game->recent_success(), 0.6F);
}

// The third PSI rule: the paper's update with the player's own learning rate, which starts at its largest,
// shrinks while the player's results lie near the PSI played at, grows while they keep surprising and
// never leaves [adaptive_rate_min, adaptive_rate_max]; another player starts afresh.
TEST_F(GameTest, AdaptiveRateRuleGrowsTheLearningRateOnSurpriseAndShrinksItOtherwise) {
  GameParams p;
  p.psi_rule = PsiRule::kAdaptiveRate;
  p.adaptive_rate_min = 10.0F;
  p.adaptive_rate_max = 40.0F;
  p.adaptive_grow = 2.0F;
  p.adaptive_shrink = 0.5F;
  p.adaptive_tolerance = 0.3F;
  p.recent_average_weight = 0.5F;
  p.learning_rate = 100;  // not used by this rule
  p.rest_after_game_s = 0.0;
  make(p);
  reach_evaluate();
  EXPECT_FLOAT_EQ(game->adaptive_rate(), 40.0F);
  auto lose_and_expect = [&](float surprise, float rate, float psi) {
    run_s(20.0);
    EXPECT_NEAR(game->recent_surprise(), surprise, 1e-5F);
    EXPECT_FLOAT_EQ(game->adaptive_rate(), rate);
    expect_every_case_psi(psi);
  };
  // Played at 0.5 and lost: surprise 0.5 * (0 - 0.5) = -0.25, within 0.3, so the rate halves to 20.
  lose_and_expect(-0.25F, 20.0F, 0.5F - 0.2F * 0.5F);  // 0.4
  // At 0.4: -0.325 beyond the tolerance, the rate doubles to 40.
  lose_and_expect(-0.325F, 40.0F, 0.4F - 0.4F * 0.4F);  // 0.24
  // At 0.24: -0.2825, 20; at 0.192: -0.23725, 10; then the smallest rate holds.
  lose_and_expect(-0.2825F, 20.0F, 0.24F - 0.2F * 0.24F);        // 0.192
  lose_and_expect(-0.23725F, 10.0F, 0.192F - 0.1F * 0.192F);     // 0.1728
  lose_and_expect(-0.205025F, 10.0F, 0.1728F - 0.1F * 0.1728F);  // 0.15552
  EXPECT_EQ(take(EventKind::kPeriodEnded).size(), 5U);
  // Another player: the largest rate and no surprise again.
  player_id = 4;
  run(1);  // the game is abandoned: its cases belong to player 3
  ASSERT_EQ(game->state(), State::kRoam);
  ball = true;
  run_s(0.6);
  ASSERT_EQ(game->state(), State::kApproach);
  ball = false;
  run_s(3.2);
  ASSERT_EQ(game->state(), State::kEvaluate);
  EXPECT_FLOAT_EQ(game->adaptive_rate(), 40.0F);
  EXPECT_FLOAT_EQ(game->recent_surprise(), 0.0F);
}

// The default rule is the paper's: the same periods as above under kPaper give (L/100)(T - psi).
TEST_F(GameTest, DefaultRuleIsThePapers) {
  EXPECT_EQ(GameParams{}.psi_rule, PsiRule::kPaper);
  reach_evaluate();
  run_s(20.0);
  for (const cbr::Case& c : cases->cases()) {
    EXPECT_FLOAT_EQ(c.psi, 0.3F);
  }
}

TEST_F(GameTest, LearningRateZeroNeverChangesPsi) {
  GameParams p;
  p.learning_rate = 0;
  make(p);
  for (int g = 0; g < 3; ++g) {
    reach_evaluate();
    run_s(25.0);  // one Negative period
    person = {1.0 + 0.3 * g, 0.2 * g, core::kPi - 0.1 * g};
    run_s(3.0);
    ball = true;
    run_s(0.2);  // Positive
    EXPECT_FLOAT_EQ(game->psi(), 0.5F);
    run_s(15.0);  // Avoid, then rest in Roam
    person = {1.5, 0.0, core::kPi};
  }
  EXPECT_EQ(game->counters().games_positive, 3U);
  ASSERT_GT(cases->size(), 0U);
  for (const cbr::Case& c : cases->cases()) {
    EXPECT_EQ(c.psi, 0.5F);
  }
}

TEST_F(GameTest, MaxPeriodsEndsTheGameNegative) {
  GameParams p;
  p.max_periods_per_game = 2;
  make(p);
  reach_evaluate();
  run_s(40.1);
  EXPECT_EQ(game->state(), State::kRoam);
  const auto ended = take(EventKind::kGameEnded);
  ASSERT_EQ(ended.size(), 1U);
  EXPECT_EQ(ended[0].result, Result::kNegative);
  EXPECT_EQ(ended[0].count, 2U);
}

TEST_F(GameTest, SwitchBounceIsFiltered) {
  reach_approach();
  // 60 ms pulses (shorter than the 100 ms settle time) never count as a pick-up.
  for (int i = 0; i < 10; ++i) {
    ball = false;
    run(3);
    ball = true;
    run(3);
  }
  EXPECT_EQ(game->state(), State::kApproach);
  EXPECT_GT(game->counters().bounces_filtered, 5U);
  // A bouncing pick-up that then stays down counts once.
  ball = false;
  run(2);
  ball = true;
  run(1);
  ball = false;
  run_s(0.2);
  EXPECT_EQ(game->state(), State::kAvoid);
  EXPECT_EQ(take(EventKind::kGameStarted).size(), 1U);
  // Bounce while returning: one Positive result only.
  run_s(3.0);
  ASSERT_EQ(game->state(), State::kEvaluate);
  for (int i = 0; i < 3; ++i) {
    ball = true;
    run(2);
    ball = false;
    run(2);
  }
  ball = true;
  run_s(0.3);
  EXPECT_EQ(take(EventKind::kPeriodEnded).size(), 1U);
  EXPECT_EQ(game->state(), State::kAvoid);
}

TEST_F(GameTest, BallTakenWhileRoamingWithoutAPersonIsUnexpected) {
  run_s(1.0);
  ball = false;
  run_s(0.3);
  EXPECT_EQ(game->state(), State::kRoam);
  const auto u = take(EventKind::kUnexpectedSwitch);
  ASSERT_EQ(u.size(), 1U);
  EXPECT_FALSE(u[0].ball_in_cup);
  EXPECT_EQ(u[0].from, State::kRoam);
  // Put back: normal, no event; then taken with a person right there: a game starts at once.
  ball = true;
  run_s(0.3);
  EXPECT_EQ(take(EventKind::kUnexpectedSwitch).size(), 1U);
  person_present = true;
  run(1);
  ball = false;
  run_s(0.3);
  EXPECT_EQ(game->state(), State::kAvoid);
  EXPECT_EQ(take(EventKind::kGameStarted).size(), 1U);
}

TEST_F(GameTest, BallReturnedDuringTheFirstAvoidIsAPositiveGame) {
  reach_approach();
  ball = false;
  run_s(0.5);
  ASSERT_EQ(game->state(), State::kAvoid);
  ball = true;
  run_s(0.3);
  EXPECT_EQ(game->state(), State::kAvoid);
  EXPECT_TRUE(game->avoid_ends_game());
  ASSERT_EQ(take(EventKind::kGameEnded).size(), 1U);
  EXPECT_EQ(take(EventKind::kGameEnded)[0].result, Result::kPositive);
  EXPECT_EQ(take(EventKind::kPeriodEnded)[0].count, 0U);  // no case visited yet
}

TEST_F(GameTest, BallTakenAgainRightAfterReturningStartsANewGame) {
  reach_evaluate();
  ball = true;
  run_s(0.3);
  ASSERT_TRUE(game->avoid_ends_game());
  ball = false;
  run_s(0.3);
  EXPECT_EQ(game->state(), State::kAvoid);
  EXPECT_FALSE(game->avoid_ends_game());
  const auto started = take(EventKind::kGameStarted);
  ASSERT_EQ(started.size(), 2U);
  EXPECT_EQ(started[1].game_id, started[0].game_id + 1);
}

TEST_F(GameTest, StaleCupMakesNoEdges) {
  reach_approach();
  cup_valid = false;
  ball = false;
  run_s(1.0);
  EXPECT_EQ(game->state(), State::kApproach);
  cup_valid = true;
  run_s(0.3);  // the new level counts once the switch is trusted again
  EXPECT_EQ(game->state(), State::kAvoid);
}

TEST_F(GameTest, PlayerLostInApproachReturnsToRoam) {
  reach_approach();
  person_present = false;
  run_s(4.9);
  EXPECT_EQ(game->state(), State::kApproach);
  run_s(0.2);
  EXPECT_EQ(game->state(), State::kRoam);
  EXPECT_TRUE(take(EventKind::kGameEnded).empty());  // no game had started
}

TEST_F(GameTest, PlayerLostInEvaluateAbandonsTheGameAndLearnsNothing) {
  reach_evaluate();
  run_s(2.0);
  ASSERT_GT(cases->visited_count(), 0U);
  person_present = false;
  run_s(5.2);
  EXPECT_EQ(game->state(), State::kRoam);
  const auto ended = take(EventKind::kGameEnded);
  ASSERT_EQ(ended.size(), 1U);
  EXPECT_EQ(ended[0].result, Result::kAbandoned);
  EXPECT_TRUE(take(EventKind::kPeriodEnded).empty());
  for (const cbr::Case& c : cases->cases()) {
    EXPECT_EQ(c.psi, 0.5F);
  }
  // A short occlusion does not end a game.
  person_present = true;
  run_s(12.0);  // rest after the game, then approach
  reach_evaluate();
  person_present = false;
  run_s(2.0);
  person_present = true;
  run_s(4.0);
  EXPECT_EQ(game->state(), State::kEvaluate);
}

TEST_F(GameTest, PlayerLostInTheFirstAvoidAbandons) {
  reach_approach();
  ball = false;
  run_s(0.2);
  person_present = false;
  // The loss is timed across Avoid -> Evaluate: 5 s after the last sighting the game is over.
  run_s(4.5);
  EXPECT_EQ(game->state(), State::kEvaluate);
  run_s(0.6);
  EXPECT_EQ(game->state(), State::kRoam);
  const auto ended = take(EventKind::kGameEnded);
  ASSERT_EQ(ended.size(), 1U);
  EXPECT_EQ(ended[0].result, Result::kAbandoned);
}

TEST_F(GameTest, AnOfferNotTakenIsGivenUpAfterTheApproachTimeout) {
  // A bystander stands in front of the robot and never takes the ball: the robot does not wait for ever.
  reach_approach();
  run_s(params.approach_timeout_s - 1.0);  // reach_approach spent about 0.5 s of it in Approach
  EXPECT_EQ(game->state(), State::kApproach);
  run_s(1.0);
  EXPECT_EQ(game->state(), State::kRoam);
  EXPECT_TRUE(take(EventKind::kGameStarted).empty());
  GameParams forever;
  forever.approach_timeout_s = 0.0;
  make(forever);
  events.clear();
  reach_approach();
  run_s(120.0);
  EXPECT_EQ(game->state(), State::kApproach);
}

TEST_F(GameTest, AnotherPlayerNamedDuringAGameAbandonsItAndLearnsNothing) {
  reach_evaluate();
  run_s(2.0);
  ASSERT_GT(cases->visited_count(), 0U);
  player_id = 4;  // the operator: this is someone else
  run(1);
  EXPECT_EQ(game->state(), State::kRoam);
  const auto ended = take(EventKind::kGameEnded);
  ASSERT_EQ(ended.size(), 1U);
  EXPECT_EQ(ended[0].result, Result::kAbandoned);
  EXPECT_EQ(ended[0].player, 3U);
  EXPECT_TRUE(take(EventKind::kPeriodEnded).empty());
  // The ball is put back; the next game is filed under the new player.
  ball = true;
  run_s(params.rest_after_game_s + 0.6);
  ASSERT_EQ(game->state(), State::kApproach);
  ball = false;
  run_s(0.2);
  const auto started = take(EventKind::kGameStarted);
  ASSERT_EQ(started.size(), 2U);
  EXPECT_EQ(started[1].player, 4U);
}

TEST_F(GameTest, TurnsToSeeWhereItBacksAwayInsteadOfFacingThePerson) {
  // Avoid backs straight away from the person ahead: beyond motion_view_rad from ahead, so the robot turns
  // (either way would do; the motion's side decides) instead of holding its face to the person.
  person = core::Pose2{1.5, 0.05, core::kPi};
  reach_approach();
  ball = false;
  const core::Twist2 v = run(8);
  ASSERT_EQ(game->state(), State::kAvoid);
  EXPECT_LT(v.vx, 0.0);
  EXPECT_LT(v.omega, -0.2);  // the motion points back and to the right: turn right, towards it
  GameParams facing;
  facing.motion_view_rad = 0.0;
  make(facing);
  events.clear();
  reach_approach();
  ball = false;
  const core::Twist2 f = run(8);
  EXPECT_GT(f.omega, 0.0);  // facing the person, who is slightly to the left
}

TEST_F(GameTest, ApproachWaitsFacingAPersonWhoComesCloserThanTheWaitingPoint) {
  // The person walked up to 0.5 m, in front of the robot and facing it, to take the ball: the robot does
  // not back off to the waiting point 0.7 m out (blind, and turning the cup away); it stands and faces them.
  person = core::Pose2{0.5, 0.1, core::kPi};
  reach_approach();
  const core::Twist2 v = run(1);
  ASSERT_EQ(game->state(), State::kApproach);
  EXPECT_EQ(v.vx, 0.0);
  EXPECT_EQ(v.vy, 0.0);
  EXPECT_GT(v.omega, 0.0);  // towards the person, slightly to the left
}

TEST_F(GameTest, TurnsToSeeWhereItBacksAwayWhileApproaching) {
  // The person ahead on the robot's left, turned so that the robot is beside them: it goes round by the
  // detour point at their side, which lies behind the robot on its right. Facing the person would turn
  // left, into the blind back-up.
  person = core::Pose2{0.3, 0.6, 150.0 * core::kPi / 180.0};
  reach_approach();
  const core::Twist2 v = run(1);
  ASSERT_EQ(game->state(), State::kApproach);
  ASSERT_LT(v.vx, 0.0);
  ASSERT_GT(std::abs(std::atan2(v.vy, v.vx)), params.motion_view_rad);
  EXPECT_LT(v.omega, -0.2);  // towards the motion (back and to the right), not towards the person (left)
}

TEST_F(GameTest, TurnsToSeeWhereTheFieldMovesItInEvaluate) {
  // A learnt PSI of 1 puts the field's minimum 2 m out: the robot backs away from the person 1.2 m ahead,
  // slightly to the left. It turns towards its motion, not to the person.
  person = {1.2, 0.05, core::kPi};
  ASSERT_EQ(cases->load({.id = 1, .player = 3, .x = 1.2F, .y = 0.05F, .heading = 3.14F, .psi = 1.0F}),
            cbr::LoadStatus::kOk);
  reach_evaluate();
  const core::Twist2 v = run(1);
  ASSERT_LT(v.vx, -0.05);
  ASSERT_GT(std::abs(std::atan2(v.vy, v.vx)), params.motion_view_rad);
  EXPECT_GT(std::abs(v.omega), 0.2);
  EXPECT_EQ(v.omega > 0.0, v.vy > 0.0);  // the turn's side is the motion's side
}

TEST_F(GameTest, AnEvaluateWhoseMotionIsRefusedMovesOffInAFreeDirectionAwayFromThePlayer) {
  // PSI 1: the field backs the robot away from the person 1.2 m ahead, into a wall the envelope stops it
  // at. After stuck_escape_s of refusal the robot moves sideways along the wall (free, not towards the
  // player) for escape_duration_s, then follows the field again.
  backing_into_a_wall();
  run_s(params.stuck_escape_s - 0.5);
  const core::Twist2 field = run(1);
  ASSERT_LT(field.vx, -0.05);  // still the field's retreat, refused
  run_s(0.6);
  const core::Twist2 escape = run(1);
  EXPECT_EQ(game->state(), State::kEvaluate);
  EXPECT_EQ(game->counters().escapes, 1U);
  EXPECT_NEAR(std::hypot(escape.vx, escape.vy), params.escape_speed, 1e-9);
  EXPECT_LE(escape.vx, 1e-9);  // no part towards the player
  const core::Vec2 dir = escape.linear() / params.escape_speed;
  EXPECT_GT(motion::free_distance(obstacles, dir, 0.28), 1.0);
  // Refused during the escape counts from its end; after it the field again.
  run_s(params.escape_duration_s);
  EXPECT_LT(run(1).vx, -0.05);
  EXPECT_EQ(game->counters().escapes, 1U);
}

TEST_F(GameTest, StuckAfterEveryEscapeEndsTheGameInsteadOfStandingForEver) {
  backing_into_a_wall();  // every escape ends refused again
  const double cycle = params.stuck_escape_s + params.escape_duration_s;
  run_s(cycle * params.max_escapes_per_game + 1.0);
  ASSERT_EQ(game->state(), State::kEvaluate);
  EXPECT_EQ(game->counters().escapes, params.max_escapes_per_game);
  run_s(params.stuck_escape_s);
  EXPECT_EQ(game->state(), State::kRoam);
  EXPECT_EQ(game->counters().games_ended_stuck, 1U);
  const std::vector<GameEvent> ended = take(EventKind::kGameEnded);
  ASSERT_EQ(ended.size(), 1U);
  EXPECT_EQ(ended[0].result, Result::kAbandoned);
}

TEST_F(GameTest, ABoxedInEvaluateStandsAndEndsTheGameAfterItsAttempts) {
  // Points all round at 0.4 m: no direction is free. Each attempt leaves the robot standing (a player who
  // can hand the ball back catches it meanwhile); after max_escapes_per_game attempts the game ends.
  person = {1.2, 0.0, core::kPi};
  reach_evaluate();
  for (int i = 0; i < 64; ++i) {
    obstacles.push_back(core::unit_vector(core::kTwoPi * i / 64) * 0.4);
  }
  motion_refused = true;
  run_s(params.stuck_escape_s + 0.1);
  EXPECT_EQ(game->state(), State::kEvaluate);
  EXPECT_EQ(game->counters().escapes, 0U);
  run_s(params.stuck_escape_s * params.max_escapes_per_game + 0.5);
  EXPECT_EQ(game->state(), State::kRoam);
  EXPECT_EQ(game->counters().escapes, 0U);
  EXPECT_EQ(game->counters().games_ended_stuck, 1U);
}

TEST_F(GameTest, ARefusalThatEndsIsNoStuckEvaluate) {
  person = {1.2, 0.0, core::kPi};
  reach_evaluate();
  for (int i = 0; i < 10; ++i) {
    motion_refused = true;
    run_s(params.stuck_escape_s - 1.0);
    motion_refused = false;
    run_s(0.1);
  }
  EXPECT_EQ(game->counters().escapes, 0U);
  EXPECT_EQ(game->state(), State::kEvaluate);
}

TEST_F(GameTest, AMotionTheEnvelopeRefusesIsNotTurnedToAndThePlayerStaysFaced) {
  // As above, but the envelope refuses the retreat (a wall behind): the robot does not move, so it does
  // not turn its back on the player to see there; it keeps facing them.
  person = {1.2, 0.05, core::kPi};
  ASSERT_EQ(cases->load({.id = 1, .player = 3, .x = 1.2F, .y = 0.05F, .heading = 3.14F, .psi = 1.0F}),
            cbr::LoadStatus::kOk);
  reach_evaluate();
  motion_refused = true;
  const core::Twist2 v = run(1);
  ASSERT_LT(v.vx, -0.05);
  EXPECT_NEAR(v.omega, params.face_gain * std::atan2(0.05, 1.2), 1e-9);
}

TEST_F(GameTest, LooksForAPlayerLostInEvaluateWhereTheyWereLastSeen) {
  // The player was last seen to the left near the edge of the laser's view, then lost: the robot turns in
  // place towards them (to the left) instead of standing still until the lost timeout ends the game.
  person = {0.3, 1.3, -1.4};
  reach_evaluate();
  person_present = false;
  const core::Twist2 v = run(1);
  EXPECT_EQ(v.vx, 0.0);
  EXPECT_EQ(v.vy, 0.0);
  EXPECT_NEAR(v.omega, params.max_face_rate, 1e-9);
  EXPECT_EQ(game->state(), State::kEvaluate);
}

TEST_F(GameTest, LooksForAPlayerLostInApproachWhereTheyWereLastSeen) {
  person = {0.6, -1.0, 1.8};  // to the right
  reach_approach();
  person_present = false;
  const core::Twist2 v = run(1);
  EXPECT_EQ(v.vx, 0.0);
  EXPECT_EQ(v.vy, 0.0);
  EXPECT_LT(v.omega, -0.5);
  EXPECT_EQ(game->state(), State::kApproach);
}

TEST_F(GameTest, RestsAfterAGameBeforeApproachingAgain) {
  reach_evaluate();
  ball = true;
  run_s(3.3);
  ASSERT_EQ(game->state(), State::kRoam);
  run_s(6.0);  // 9.3 s after the game ended: still resting
  EXPECT_EQ(game->state(), State::kRoam);
  run_s(1.5);
  EXPECT_EQ(game->state(), State::kApproach);
}

TEST_F(GameTest, AvoidBacksAwayFromThePerson) {
  reach_approach();
  ball = false;
  const core::Twist2 v = run(8);
  ASSERT_EQ(game->state(), State::kAvoid);
  EXPECT_NEAR(v.vx, -params.avoid_speed, 1e-9);
}

TEST_F(GameTest, EvaluateFollowsTheFieldForTheRetrievedPsi) {
  // The person 1.2 m ahead, facing the robot. A learnt PSI of 0 puts the field's minimum 0.76 m in front of
  // them: the robot moves in (vx > 0). PSI 1 puts it 2 m out: the robot backs away (vx < 0).
  for (const float learnt : {0.0F, 1.0F}) {
    make();
    events.clear();
    person = {1.2, 0.0, core::kPi};
    ASSERT_EQ(cases->load({.id = 1, .player = 3, .x = 1.2F, .y = 0.0F, .heading = 3.14F, .psi = learnt}),
              cbr::LoadStatus::kOk);
    reach_evaluate();
    const core::Twist2 v = run(1);
    EXPECT_EQ(game->psi(), learnt);
    EXPECT_EQ(game->current_case(), 1U);
    if (learnt < 0.5F) {
      EXPECT_GT(v.vx, 0.05);
    } else {
      EXPECT_LT(v.vx, -0.05);
    }
    EXPECT_NEAR(v.vy, 0.0, 1e-6);
  }
}

// The case base's view of the cases, to compare before and after a hold.
struct CaseState {
  cbr::CaseId id;
  float psi;
  std::uint32_t visits;
  std::int64_t updated_ns;
  bool operator==(const CaseState&) const = default;
};
std::vector<CaseState> case_states(const cbr::CaseBase& cases) {
  std::vector<CaseState> out;
  for (const cbr::Case& c : cases.cases()) {
    out.push_back({c.id, c.psi, c.visits, c.updated_ns});
  }
  return out;
}

TEST_F(GameTest, AHoldLongerThanTheEvaluationPeriodExpiresNothing) {
  reach_evaluate();
  run_s(5.0);
  const std::vector<CaseState> before = case_states(*cases);
  ASSERT_FALSE(before.empty());
  const std::size_t visited = cases->visited_count();
  const std::uint64_t lookups = cases->counters().lookups;
  const double elapsed = game->period_elapsed_s(last_now());
  hold_s(30.0);  // longer than the 20 s period
  EXPECT_EQ(game->state(), State::kEvaluate);
  EXPECT_EQ(game->period(), 1U);
  EXPECT_NEAR(game->period_elapsed_s(last_now()), elapsed, 1e-9);  // the period's clock stood still
  EXPECT_EQ(case_states(*cases), before);
  EXPECT_EQ(cases->visited_count(), visited);
  EXPECT_EQ(cases->counters().lookups, lookups);  // not even looked at
  EXPECT_EQ(cases->pending_changes(), before.size());
  EXPECT_EQ(game->counters().periods_negative, 0U);
  // Released: the period goes on from where it stood and expires 20 s after it began, holds left out.
  run_s(14.8);
  EXPECT_EQ(game->period(), 1U);
  EXPECT_TRUE(take(EventKind::kPeriodEnded).empty());
  run_s(0.2);
  const auto periods = take(EventKind::kPeriodEnded);
  ASSERT_EQ(periods.size(), 1U);
  EXPECT_EQ(periods[0].result, Result::kNegative);
  EXPECT_EQ(periods[0].period, 1U);
  EXPECT_EQ(game->period(), 2U);
}

TEST_F(GameTest, AfterAHoldInEvaluateThePeriodCanStillEndPositive) {
  reach_evaluate();
  run_s(5.0);
  hold_s(30.0);
  run_s(1.0);
  ball = true;
  run_s(0.2);
  EXPECT_EQ(game->state(), State::kAvoid);
  const auto periods = take(EventKind::kPeriodEnded);
  ASSERT_EQ(periods.size(), 1U);
  EXPECT_EQ(periods[0].result, Result::kPositive);
  EXPECT_EQ(periods[0].period, 1U);
  EXPECT_EQ(take(EventKind::kGameEnded)[0].result, Result::kPositive);
  for (const cbr::Case& c : cases->cases()) {
    EXPECT_FLOAT_EQ(c.psi, 0.7F);  // learnt once, Positive
  }
}

TEST_F(GameTest, AvoidsThreeSecondsDoNotRunOutWhileHeld) {
  reach_approach();
  ball = false;
  run_s(0.2);  // taken: Avoid from 0.1 s on (the cup's settle time)
  ASSERT_EQ(game->state(), State::kAvoid);
  run_s(1.0);
  hold_s(10.0);
  EXPECT_EQ(game->state(), State::kAvoid);
  run_s(1.6);  // 2.7 s of Avoid
  EXPECT_EQ(game->state(), State::kAvoid);
  EXPECT_LT(run(1).vx, 0.0);  // still backing away
  run_s(0.4);
  EXPECT_EQ(game->state(), State::kEvaluate);
  // The Avoid after the ball came back waits the same way.
  run_s(2.0);
  ball = true;
  run_s(0.2);
  ASSERT_EQ(game->state(), State::kAvoid);
  ASSERT_TRUE(game->avoid_ends_game());
  run_s(1.0);
  hold_s(10.0);
  run_s(1.6);
  EXPECT_EQ(game->state(), State::kAvoid);
  run_s(0.4);
  EXPECT_EQ(game->state(), State::kRoam);
}

TEST_F(GameTest, ThePlayerLostClockStopsWhileHeld) {
  reach_evaluate();
  run_s(2.0);
  person_present = false;
  run_s(2.0);
  hold_s(10.0);
  run_s(2.9);  // 4.9 s without the player, the hold left out
  EXPECT_EQ(game->state(), State::kEvaluate);
  run_s(0.2);
  EXPECT_EQ(game->state(), State::kRoam);
  const auto ended = take(EventKind::kGameEnded);
  ASSERT_EQ(ended.size(), 1U);
  EXPECT_EQ(ended[0].result, Result::kAbandoned);
  EXPECT_TRUE(take(EventKind::kPeriodEnded).empty());
}

TEST_F(GameTest, TheBallReturnedDuringAHoldCountsOnRelease) {
  reach_evaluate();
  run_s(2.0);
  held = true;
  run_s(1.0);
  ball = true;  // handed back while held: nothing happens yet
  run_s(5.0);
  held = false;
  EXPECT_EQ(game->state(), State::kEvaluate);
  EXPECT_TRUE(take(EventKind::kPeriodEnded).empty());
  run_s(0.2);  // the cup's settle time after the release
  EXPECT_EQ(game->state(), State::kAvoid);
  const auto periods = take(EventKind::kPeriodEnded);
  ASSERT_EQ(periods.size(), 1U);
  EXPECT_EQ(periods[0].result, Result::kPositive);
  // Events keep the host's time: the hold is not taken out of their stamps.
  EXPECT_GT(periods[0].time, last_now() - core::from_seconds(0.2));
}

}  // namespace
}  // namespace robogame::game
