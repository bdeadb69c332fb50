// The shared command-line conventions: checked numbers, decimal integers, named choices, one-line errors
// that name the command path, help exiting 0.

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "app/cli/cli.hpp"

namespace robogame::cli {
namespace {

// Runs a validator on text. Returns its refusal ("" = accepted); text is what CLI11 would convert.
std::string validate(const CLI::Validator& v, std::string& text) {
  return v(text);
}

TEST(CliNumbers, NumberInRefusesNonFiniteTrailingTextAndTheOpenBound) {
  const CLI::Validator seconds = number_in(0.0, 3600.0, "a number of seconds", true);
  for (std::string bad : {"inf", "-inf", "nan", "1e308", "0", "-1", "3600.5", "5s", "", " 5", "0x"}) {
    EXPECT_EQ(validate(seconds, bad), "'" + bad + "' is not a number of seconds in (0, 3600]") << bad;
  }
  for (std::string good : {"3600", "0.001", "1e3", "60"}) {
    EXPECT_EQ(validate(seconds, good), "") << good;
  }
  const CLI::Validator unit = number_in(0.0, 1.0, "a number");
  std::string zero = "0";
  EXPECT_EQ(validate(unit, zero), "");  // closed lower bound
}

TEST(CliNumbers, IntegersAreDecimalAndRewrittenSoCli11ReadsTheSameNumber) {
  const CLI::Validator games = integer_in(1, 100);
  std::string leading_zero = "010";
  EXPECT_EQ(validate(games, leading_zero), "");
  EXPECT_EQ(leading_zero, "10");
  for (std::string bad : {"0x10", "1e2", "0", "101", "-5", "5.0", "", "+5"}) {
    EXPECT_EQ(validate(games, bad), "'" + bad + "' is not an integer in [1, 100]") << bad;
  }
  const CLI::Validator seed = unsigned_integer();
  std::string big = "18446744073709551615";
  EXPECT_EQ(validate(seed, big), "");
  for (std::string bad : {"18446744073709551616", "-1", "1x"}) {
    EXPECT_EQ(validate(seed, bad), "'" + bad + "' is not a non-negative integer") << bad;
  }
}

TEST(CliChoices, OneOfNamesTheWordAndTheChoices) {
  const CLI::Validator level = one_of({"info", "warn"});
  std::string loud = "loud";
  EXPECT_EQ(validate(level, loud), "'loud' is not one of info, warn");
  std::string warn = "warn";
  EXPECT_EQ(validate(level, warn), "");
}

// A tool with a nested subcommand, as robogame-tool legs train.
struct Tool {
  CLI::App app{"test tool", "tool"};
  int trees = 5;
  CLI::App* legs = nullptr;
  Tool() {
    configure(app, "1.2");
    app.require_subcommand(1);
    legs = app.add_subcommand("legs", "leg things");
    legs->require_subcommand(1);
    CLI::App* train = legs->add_subcommand("train", "train");
    train->add_option("--trees", trees)->transform(integer_in(1, 10));
  }
  std::optional<int> parse(const std::vector<std::string>& args, std::string& error) {
    return parse_args(app, args, error);
  }
};

TEST(CliParse, AUsageErrorIsOneLineNamingTheCommandPathAndTheOption) {
  {
    Tool t;
    std::string error;
    EXPECT_EQ(t.parse({"legs", "train", "--trees", "0"}, error), kExitUsage);
    EXPECT_EQ(error.rfind("tool legs train: --trees: '0' is not an integer in [1, 10]", 0), 0U) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos);
  }
  {
    Tool t;
    std::string error;
    EXPECT_EQ(t.parse({"legs", "trian"}, error), kExitUsage);
    EXPECT_EQ(error, "tool legs: 'trian' is not a command; the commands: train");
  }
  {
    Tool t;
    std::string error;
    EXPECT_EQ(t.parse({"legs", "train", "--trees", "3", "--trees", "7"}, error), std::nullopt) << error;
    EXPECT_EQ(t.trees, 7);  // the last of a repeated option
  }
}

TEST(CliParse, HelpAndVersionExitZeroOnStdout) {
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"--help"}, {"legs", "--help"}, {"legs", "train", "-h"}, {"--version"}}) {
    Tool t;
    std::string error;
    ::testing::internal::CaptureStdout();
    EXPECT_EQ(t.parse(args, error), 0) << args.back();
    const std::string out = ::testing::internal::GetCapturedStdout();
    EXPECT_TRUE(error.empty()) << error;
    EXPECT_FALSE(out.empty());
    if (args.front() == "--version") {
      EXPECT_EQ(out, "tool 1.2\n");
    } else if (args.size() == 3) {
      EXPECT_NE(out.find("Usage: tool legs train"), std::string::npos) << out;
      EXPECT_NE(out.find("--trees"), std::string::npos) << out;
    }
  }
}

}  // namespace
}  // namespace robogame::cli
