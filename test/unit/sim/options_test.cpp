// robogame-sim's command line: every option parsed, bad values refused with a message naming the option.

#include <gtest/gtest.h>

#include "app/robogame-sim/experiments/options.hpp"

namespace robogame::sim {
namespace {

TEST(SimOptions, ParsesEveryOption) {
  std::string error;
  const auto o = parse_options({"train",    "--out",   "d",       "--seed",  "7",
                                "--player", "skilled", "--games", "3",       "--learning-rate",
                                "60",       "--scale", "0.5",     "--quiet", "--no-figures",
                                "--psi",    "0.25",    "--db",    "x.db",    "--scene",
                                "s.toml"},
                               error);
  ASSERT_TRUE(o) << error;
  EXPECT_EQ(o->command, "train");
  EXPECT_EQ(o->out, "d");
  EXPECT_EQ(o->seed, 7U);
  EXPECT_EQ(o->player, PlayerPreset::kSkilled);
  EXPECT_EQ(o->games, 3);
  EXPECT_EQ(o->learning_rate, 60);
  EXPECT_DOUBLE_EQ(o->scale, 0.5);
  EXPECT_TRUE(o->quiet);
  EXPECT_TRUE(o->no_figures);
  EXPECT_DOUBLE_EQ(o->psi, 0.25);
  EXPECT_EQ(o->db, "x.db");
  EXPECT_EQ(o->scene, "s.toml");
}

TEST(SimOptions, RefusesBadValuesByName) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> bad = {
      {{}, "no command"},
      {{"play", "--seed", "-1"}, "--seed"},
      {{"play", "--games", "0"}, "--games"},
      {{"play", "--learning-rate", "101"}, "--learning-rate"},
      {{"field", "--psi", "1.5"}, "--psi"},
      {{"play", "--scale", "0"}, "--scale"},
      {{"play", "--player", "expert"}, "--player"},
      {{"play", "--out"}, "--out needs a value"},
      {{"play", "--colour"}, "unknown option"},
  };
  for (const auto& [args, expected] : bad) {
    std::string error;
    EXPECT_FALSE(parse_options(args, error));
    EXPECT_NE(error.find(expected), std::string::npos) << error;
  }
}

TEST(SimOptions, PresetsRoundTripAndScheduleFollowsSection44) {
  for (const char* name : {"unskilled", "skilled", "improving", "declining", "sideways", "schedule"}) {
    const auto p = parse_preset(name);
    ASSERT_TRUE(p) << name;
    EXPECT_EQ(preset_name(*p), name);
  }
  EXPECT_GT(parts_for_game(PlayerPreset::kSchedule, 9, 50).periods_needed, 3.0);
  EXPECT_LT(parts_for_game(PlayerPreset::kSchedule, 10, 50).periods_needed, 1.0);
  EXPECT_LT(parts_for_game(PlayerPreset::kImproving, 0, 10).walking_speed,
            parts_for_game(PlayerPreset::kImproving, 9, 10).walking_speed);
  EXPECT_GT(parts_for_game(PlayerPreset::kDeclining, 0, 10).walking_speed,
            parts_for_game(PlayerPreset::kDeclining, 9, 10).walking_speed);
  EXPECT_TRUE(parts_for_game(PlayerPreset::kSideways, 0, 1).sideways);
  EXPECT_GT(unskilled_parts().periods_needed, 3.0);  // about four periods
  EXPECT_LT(skilled_parts().periods_needed, 1.0);    // within one
}

}  // namespace
}  // namespace robogame::sim
