// Two people in the room taking turns: after each game the operator names the other player (ctl player N)
// and the other person steps in; the controller must leave the one who just played, find the other, play
// with them, and file each person's cases under their own id.

#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <vector>

#include "app/robogame-sim/experiments/game_probe.hpp"
#include "app/robogame-sim/experiments/session.hpp"
#include "app/robogame-sim/sim/bystander.hpp"
#include "app/robogame-sim/sim/scene.hpp"
#include "firmware/cbr/case_base.hpp"

namespace robogame::sim {
namespace {

TEST(TwoPeople, TakeTurnsAndEachLearnsInTheirOwnCases) {
  auto cases = std::make_unique<cbr::CaseBaseStorage<4096>>();
  SimGameSettings g;
  g.seed = 7;
  auto ctrl = make_controller(g, *cases);
  WorldParams w;
  w.evaluation_period_s = evaluation_period_s(g);
  w.avoid_s = avoid_s(g);
  SessionPlan plan;
  plan.preset = PlayerPreset::kSkilled;
  plan.games = 4;
  plan.seed = 7;
  plan.max_sim_s = 1500.0;
  const Scene room = default_scene();
  Session session(room, w, plan, *ctrl);
  World& world = session.world();
  world.add_bystander(Bystander(BystanderParams{}, w.person, room, 99));

  cbr::PlayerId operator_id = 1;  // what the operator has told the robot: who plays now
  struct Start {
    cbr::PlayerId player = 0;
    double to_player_m = 0.0;  // from the controller's player to the person holding the ball (truth)
    double to_other_m = 0.0;   // to the other person
    double apart_m = 0.0;      // between the two people (truth)
  };
  std::vector<Start> starts;
  const SessionResult r = session.run(
      [&](const TickView& v) {
        for (const game::GameEvent& e : v.out.events) {
          if (e.kind == game::EventKind::kGameStarted) {
            // Where the controller believes its player is, in the world: the telemetry's robot-frame
            // estimate placed with the robot's true pose.
            const core::Vec2 believed = v.world.robot().pose().transform(v.out.telemetry.person.position);
            const core::Vec2 other = v.world.bystanders()[0].body().pose().position;
            starts.push_back({e.player, core::distance(believed, v.world.person().pose().position),
                              core::distance(believed, other),
                              core::distance(v.world.person().pose().position, other)});
          }
          if (e.kind == game::EventKind::kGameEnded) {
            // The other person's turn: the operator says so and they change places in the world.
            operator_id = operator_id == 1 ? 2 : 1;
            world.swap_player_with_bystander(0);
          }
        }
      },
      [&](controller::Inputs& in) { in.player_id = operator_id; });

  ASSERT_FALSE(r.cut_short) << r.games_done << " of 4 games in " << r.sim_s << " s";
  ASSERT_EQ(starts.size(), 4U);
  int together = 0;
  for (std::size_t i = 0; i < starts.size(); ++i) {
    std::printf(
        "game %zu: player %u, controller's player %.2f m from the person with the ball, %.2f m from "
        "the other\n",
        i + 1, starts[i].player, starts[i].to_player_m, starts[i].to_other_m);
    EXPECT_EQ(starts[i].player, i % 2 == 0 ? 1U : 2U) << "game " << i + 1;
    // Matched as CLEAR-MOT matches a track (the 0.75 m gate of docs/perception.md): the estimate at the
    // moment the ball is taken may lag a person who steps in to take it.
    EXPECT_LT(starts[i].to_player_m, 0.75) << "game " << i + 1;
    // Which of the two it is can only be told while they stand apart (the simulated bodies may overlap
    // when the bystander walks through the player); such a start is counted, not judged.
    if (starts[i].apart_m > 0.6) {
      EXPECT_GT(starts[i].to_other_m, starts[i].to_player_m + 0.3) << "game " << i + 1;
    } else {
      ++together;
    }
  }
  EXPECT_LE(together, 1) << "games that started with the two people less than 0.6 m apart";
  EXPECT_TRUE(ledger_disagreements(r, 0.15).empty());
  std::size_t first = 0;
  std::size_t second = 0;
  for (const cbr::Case& c : cases->cases()) {
    first += c.player == 1 ? 1 : 0;
    second += c.player == 2 ? 1 : 0;
  }
  EXPECT_GT(first, 0U);
  EXPECT_GT(second, 0U);
  EXPECT_EQ(first + second, cases->size());
}

}  // namespace
}  // namespace robogame::sim
