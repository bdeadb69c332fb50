// A session's two ledgers: the world's hand-overs and the controller's games must be the same games with
// the same outcomes, over several seeds and player presets (the whole pipeline: simulated laser, real
// tracker, real game). And the checker itself finds each kind of disagreement.

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <string>

#include "app/robogame-sim/experiments/game_probe.hpp"
#include "app/robogame-sim/experiments/session.hpp"
#include "firmware/cbr/case_base.hpp"

namespace robogame::sim {
namespace {

using Cases = cbr::CaseBaseStorage<4096>;

// The cup's settle time (0.1 s) and two ticks.
constexpr double kMaxLag = 0.15;

SessionResult play(PlayerPreset preset, int games, std::uint64_t seed) {
  auto cases = std::make_unique<Cases>();
  SimGameSettings g;
  g.seed = seed;
  auto ctrl = make_controller(g, *cases);
  WorldParams w;
  w.evaluation_period_s = evaluation_period_s(g);
  w.avoid_s = avoid_s(g);
  SessionPlan plan;
  plan.preset = preset;
  plan.games = games;
  plan.seed = seed;
  plan.max_sim_s = 1800.0;
  Session session(default_scene(), w, plan, *ctrl);
  return session.run();
}

TEST(SimSession, WorldAndControllerAgreeOnEveryGame) {
  struct Run {
    PlayerPreset preset;
    std::uint64_t seed;
  };
  // Seed 3 with the improving player was the session where the world counted a game the controller took
  // for an unexpected cup edge (a take from a roaming robot that never offered the ball).
  const Run runs[] = {{PlayerPreset::kImproving, 3}, {PlayerPreset::kUnskilled, 5},
                      {PlayerPreset::kSkilled, 1},   {PlayerPreset::kSideways, 3},
                      {PlayerPreset::kSchedule, 2},  {PlayerPreset::kDeclining, 4}};
  for (const Run& run : runs) {
    const std::string name = std::string(preset_name(run.preset)) + " seed " + std::to_string(run.seed);
    const SessionResult r = play(run.preset, 3, run.seed);
    ASSERT_FALSE(r.cut_short) << name;
    EXPECT_EQ(r.games_done, 3) << name;
    EXPECT_EQ(r.controller_games.size(), 3U) << name;
    EXPECT_EQ(r.world_games.size(), 3U) << name;
    EXPECT_EQ(r.unexpected_switch, 0U) << name;
    for (const std::string& line : ledger_disagreements(r, kMaxLag)) {
      ADD_FAILURE() << name << ": " << line;
    }
    // The session ended on the tick the controller ended its last game.
    ASSERT_FALSE(r.controller_games.empty());
    EXPECT_NEAR(r.controller_games.back().ended_s, r.sim_s, 1e-9) << name;
  }
}

// Wedged between the wall and a table leg, facing the wall (seen in a four-hour learning-rate session that
// never ended): every direction in the laser's view is blocked, and the roamer must turn round and leave
// rather than swing between two blocked directions for ever. (From heading -0.56, as in that session, it
// turns round but the envelope then holds it: see docs/simulator.md.)
TEST(SimSession, RoamingRobotLeavesThePocketBetweenWallAndTable) {
  for (const double heading : {-0.2, -1.0}) {
    auto cases = std::make_unique<Cases>();
    SimGameSettings g;
    auto ctrl = make_controller(g, *cases);
    World world(default_scene(), WorldParams{}, skilled_parts(), 2);
    const core::Pose2 start{5.51, 0.32, heading};
    world.place(start, {1.0, 3.0, 0.0});  // the person far away, across the room
    controller::Outputs out;
    double farthest = 0.0;
    for (int i = 0; i < 1500; ++i) {  // 30 s
      world.step(out.command);
      ctrl->step(world.inputs(), out);
      farthest = std::max(farthest, core::distance(world.robot().pose().position, start.position));
    }
    EXPECT_GT(farthest, 0.5) << "heading " << heading;
  }
}

TEST(SimSession, LedgerCheckFindsEachKindOfDisagreement) {
  SessionResult agree;
  agree.world_games = {{10.0, 50.0, false}, {70.0, 90.0, true}};
  agree.controller_games = {{1, 10.1, 50.1, game::Result::kPositive, 2},
                            {2, 70.1, 85.0, game::Result::kAbandoned, 1}};
  EXPECT_TRUE(ledger_disagreements(agree, kMaxLag).empty());

  SessionResult missing = agree;
  missing.controller_games.pop_back();
  EXPECT_EQ(ledger_disagreements(missing, kMaxLag).size(), 1U);

  SessionResult late = agree;
  late.controller_games[0].started_s = 12.0;  // the controller missed the take
  EXPECT_EQ(ledger_disagreements(late, kMaxLag).size(), 1U);

  SessionResult outcome = agree;
  outcome.controller_games[0].result = game::Result::kAbandoned;  // handed back, but not Positive
  EXPECT_EQ(ledger_disagreements(outcome, kMaxLag).size(), 1U);

  SessionResult positive_without_return = agree;
  positive_without_return.controller_games[1].result = game::Result::kPositive;
  EXPECT_EQ(ledger_disagreements(positive_without_return, kMaxLag).size(), 1U);
}

}  // namespace
}  // namespace robogame::sim
