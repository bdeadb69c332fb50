// robogame-sim's command line: every option parsed, bad values refused with a message naming the option.

#include <gtest/gtest.h>

#include "app/robogame-sim/experiments/options.hpp"

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "app/robogame-sim/experiments/game_probe.hpp"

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
      {{}, "robogame-sim: A subcommand is required"},
      {{"fly"}, "fly"},
      {{"play", "--seed", "-1"}, "robogame-sim play: --seed: '-1' is not a non-negative integer"},
      {{"play", "--seed", "0x10"}, "--seed: '0x10'"},
      {{"play", "--games", "0"}, "--games: '0' is not an integer in [1, 100000]"},
      {{"play", "--learning-rate", "101"}, "--learning-rate: '101' is not an integer in [0, 100]"},
      {{"field", "--psi", "1.5"}, "--psi: '1.5' is not a number in [0, 1]"},
      {{"field", "--psi", "nan"}, "--psi: 'nan'"},
      {{"play", "--scale", "0"}, "--scale: '0' is not a number in (0, 1]"},
      {{"record", "--duration", "inf"}, "--duration: 'inf' is not a number of seconds in (0, 3600]"},
      {{"record", "--duration", "5s"}, "--duration: '5s'"},
      {{"record", "--dropout", "1.5"}, "--dropout: '1.5' is not a probability in [0, 0.9]"},
      {{"record", "--half-angle", "nan"}, "--half-angle: 'nan'"},
      {{"play", "--player", "expert"}, "--player: 'expert' is not one of unskilled"},
      {{"play", "--out"}, "--out"},
      {{"play", "--colour"}, "--colour"},
  };
  for (const auto& [args, expected] : bad) {
    std::string error;
    int exit_code = 0;
    EXPECT_FALSE(parse_options(args, error, exit_code));
    EXPECT_EQ(exit_code, 2);
    EXPECT_NE(error.find(expected), std::string::npos) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << "one line: " << error;
  }
}

// An option given twice keeps its last value, as the hand-written parser did.
TEST(SimOptions, TheLastOfARepeatedOptionWins) {
  std::string error;
  const auto o = parse_options({"play", "--seed", "3", "--out", "a", "--seed", "4", "--out", "b"}, error);
  ASSERT_TRUE(o) << error;
  EXPECT_EQ(o->seed, 4U);
  EXPECT_EQ(o->out, "b");
}

// Leading zeros are decimal (CLI11 alone would read "010" as octal 8).
TEST(SimOptions, IntegersAreDecimal) {
  std::string error;
  const auto o = parse_options({"play", "--seed", "010", "--games", "012"}, error);
  ASSERT_TRUE(o) << error;
  EXPECT_EQ(o->seed, 10U);
  EXPECT_EQ(o->games, 12);
}

// --help of the program and of every subcommand prints on stdout and ends the run with exit 0.
TEST(SimOptions, HelpOfEveryCommandExitsZero) {
  std::vector<std::vector<std::string>> helps = {{"--help"}, {"help"}, {"-h"}};
  for (const SimCommand& c : sim_commands()) {
    helps.push_back({std::string(c.name), "--help"});
  }
  ASSERT_GE(helps.size(), 11U);  // play, train, adapt, trajectories, learning-rate, field, all, record
  for (const auto& args : helps) {
    std::string error;
    int exit_code = 2;
    ::testing::internal::CaptureStdout();
    EXPECT_FALSE(parse_options(args, error, exit_code)) << args.front();
    const std::string out = ::testing::internal::GetCapturedStdout();
    EXPECT_EQ(exit_code, 0) << args.front();
    EXPECT_TRUE(error.empty()) << error;
    EXPECT_NE(out.find("Usage: robogame-sim"), std::string::npos) << args.front() << ": " << out;
  }
}

TEST(SimOptions, PresetsRoundTripAndScheduleFollowsSection44) {
  for (const char* name :
       {"unskilled", "skilled", "improving", "declining", "sideways", "schedule", "waiting"}) {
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
  // The schedule is fixed (no spread, no effort limit); the presets' efforts are drawn, the skilled one's
  // median the larger.
  EXPECT_EQ(parts_for_game(PlayerPreset::kSchedule, 0, 50).handback_spread, 0.0);
  EXPECT_GT(skilled_parts().effort_m, 2.0 * unskilled_parts().effort_m);
  EXPECT_GT(unskilled_parts().effort_spread, 0.0);
  EXPECT_GT(skilled_parts().effort_spread, 0.0);
  EXPECT_NEAR(parts_at(0.5).effort_m, std::sqrt(unskilled_parts().effort_m * skilled_parts().effort_m), 1e-9);
}

// --player-file defines players as [player.NAME] tables: the named one is used, every table is checked, and
// a missing name, a bad value or an unknown key is refused naming the file, line and key.
TEST(SimOptions, PlayerFileDefinesMorePlayers) {
  const std::string path = ::testing::TempDir() + "/sim_players.toml";
  {
    std::ofstream f(path);
    f << "[player.slow]\nskill = 0.2\nwalking_speed = 0.3\nhandback_spread = 0.0\neffort_m = 0.7\n"
         "[player.quick]\nskill = 0.9\nsideways = true\n";
  }
  std::string error;
  const auto o = parse_options({"play", "--player-file", path, "--player", "slow"}, error);
  ASSERT_TRUE(o) << error;
  ASSERT_TRUE(o->player_parts);
  EXPECT_FALSE(o->player);
  EXPECT_EQ(o->player_name, "slow");
  EXPECT_DOUBLE_EQ(o->player_parts->walking_speed, 0.3);
  EXPECT_DOUBLE_EQ(o->player_parts->handback_spread, 0.0);
  EXPECT_DOUBLE_EQ(o->player_parts->effort_m, 0.7);
  EXPECT_DOUBLE_EQ(o->player_parts->reach_m, parts_at(0.2).reach_m);  // the rest from the skill
  const auto q = parse_options({"play", "--player", "quick", "--player-file", path}, error);
  ASSERT_TRUE(q) << error;
  EXPECT_TRUE(q->player_parts->sideways);
  EXPECT_FALSE(parse_options({"play", "--player-file", path, "--player", "nobody"}, error));
  EXPECT_NE(error.find("player.nobody: no such table"), std::string::npos) << error;
  EXPECT_FALSE(parse_options({"play", "--player-file", path}, error));
  EXPECT_NE(error.find("--player NAME"), std::string::npos) << error;
  {
    std::ofstream f(path);
    f << "[player.slow]\nwalking_speed = 9\neffort_m = 0\n[player.other]\nspeed = 1\n";
  }
  EXPECT_FALSE(parse_options({"play", "--player-file", path, "--player", "slow"}, error));
  EXPECT_NE(error.find(":2: player.slow.walking_speed"), std::string::npos) << error;
  EXPECT_NE(error.find(":3: player.slow.effort_m"), std::string::npos) << error;
  EXPECT_NE(error.find("player.other.speed"), std::string::npos) << error;
}

// The calibration's player file (docs/experiments.md) states the shipped presets' parts exactly, so that
// its variants differ from the presets only in the parts they name; each of its tables is valid.
TEST(SimOptions, CalibrationPlayersStateTheShippedPresets) {
  const std::string path = std::string(ROBOGAME_SOURCE_DIR) + "/config/players/calibration.toml";
  const std::pair<const char*, SkillParts> shipped[] = {{"unskilled_shipped", unskilled_parts()},
                                                        {"skilled_shipped", skilled_parts()}};
  for (const auto& [name, want] : shipped) {
    std::string error;
    const auto o = parse_options({"train", "--player-file", path, "--player", name}, error);
    ASSERT_TRUE(o) << error;
    const SkillParts& got = *o->player_parts;
    EXPECT_EQ(got.walking_speed, want.walking_speed) << name;
    EXPECT_EQ(got.reaction_time, want.reaction_time) << name;
    EXPECT_EQ(got.reach_m, want.reach_m) << name;
    EXPECT_EQ(got.persistence, want.persistence) << name;
    EXPECT_EQ(got.effort_m, want.effort_m) << name;
    EXPECT_EQ(got.effort_spread, want.effort_spread) << name;
    EXPECT_EQ(got.periods_needed, want.periods_needed) << name;
    EXPECT_EQ(got.handback_spread, want.handback_spread) << name;
    EXPECT_EQ(got.pickup_s, want.pickup_s) << name;
    EXPECT_EQ(got.sideways, want.sideways) << name;
    EXPECT_EQ(got.waits, want.waits) << name;
  }
}

// --config takes the game core's parameters from a robogame.toml: the simulated games then run with them
// (the world's evaluation period too), --learning-rate still wins, and a bad file is refused line by line.
TEST(SimOptions, ConfigFileSetsTheGameCoreAndBadFilesSayWhy) {
  const std::string dir = ::testing::TempDir();
  const std::string good = dir + "/sim_options_good.toml";
  std::ofstream(good) << "[game]\nlearning_rate = 60\nevaluation_period_s = 15\n[field]\ngain = 2.5\n";
  std::string error;
  auto o = parse_options({"play", "--config", good}, error);
  ASSERT_TRUE(o) << error;
  EXPECT_EQ(o->config, good);
  std::vector<std::string> errors;
  ASSERT_TRUE(apply_config_file(*o, errors));
  EXPECT_TRUE(errors.empty());
  EXPECT_EQ(o->learning_rate, 60);
  EXPECT_DOUBLE_EQ(o->controller.field.gain, 2.5);
  SimGameSettings g;
  g.base = o->controller;
  g.learning_rate = o->learning_rate;
  EXPECT_DOUBLE_EQ(evaluation_period_s(g), 15.0);
  EXPECT_DOUBLE_EQ(controller_params(g).field.gain, 2.5);
  EXPECT_EQ(controller_params(g).game.learning_rate, 60);

  auto with_rate = parse_options({"play", "--config", good, "--learning-rate", "20"}, error);
  ASSERT_TRUE(with_rate);
  ASSERT_TRUE(apply_config_file(*with_rate, errors));
  EXPECT_EQ(with_rate->learning_rate, 20);

  const std::string bad = dir + "/sim_options_bad.toml";
  std::ofstream(bad) << "[game]\nlearning_rate = 140\n[field.psi0]\nattractor = { weight = 1.0 }\n";
  auto b = parse_options({"train", "--config", bad}, error);
  ASSERT_TRUE(b);
  errors.clear();
  EXPECT_FALSE(apply_config_file(*b, errors));
  ASSERT_EQ(errors.size(), 2U);
  EXPECT_EQ(errors[0], bad + ":2: game.learning_rate: 140 is out of range: allowed 0 to 100");
  EXPECT_NE(errors[1].find("field.psi0.attractor.weight"), std::string::npos);

  auto missing = parse_options({"play", "--config", dir + "/no_such_file.toml"}, error);
  ASSERT_TRUE(missing);
  errors.clear();
  EXPECT_FALSE(apply_config_file(*missing, errors));
  EXPECT_EQ(errors.size(), 1U);
  // Without --config nothing is read and the defaults stay.
  auto none = parse_options({"play"}, error);
  ASSERT_TRUE(none);
  EXPECT_TRUE(apply_config_file(*none, errors));
  EXPECT_EQ(none->learning_rate, 40);
}

TEST(SimOptions, TheHeadsFaceIsTheBuiltInFileWithoutAConfig) {
  std::string error;
  auto o = parse_options({"play"}, error);
  ASSERT_TRUE(o) << error;
  std::vector<std::string> errors;
  ASSERT_TRUE(apply_config_file(*o, errors));
  EXPECT_EQ(o->controller.face.expression_count, 11);
  EXPECT_EQ(o->controller.face.name_of(o->controller.face.expression_of[0]), "looking");
}

}  // namespace
}  // namespace robogame::sim
