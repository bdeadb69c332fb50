// The leg model's file: what is written is read back, and every kind of damage is refused by name.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>

#include "app/leg_model/leg_model_file.hpp"

namespace robogame::leg_model {
namespace {

std::unique_ptr<perception::LegModel> small_model() {
  auto model = std::make_unique<perception::LegModel>();
  model->bias = -0.75F;
  model->tree_count = 3;
  for (std::size_t t = 0; t < 3; ++t) {
    perception::LegTree& tree = model->trees[t];
    for (std::size_t k = 0; k < perception::kLegTreeSplits; ++k) {
      tree.feature[k] = static_cast<std::uint8_t>((t + k) % perception::kLegFeatureCount);
      tree.threshold[k] =
          k == 2 ? std::numeric_limits<float>::infinity() : 0.1F * static_cast<float>(k) + 0.013F;
    }
    for (std::size_t k = 0; k < perception::kLegTreeLeaves; ++k) {
      tree.leaf[k] = 0.001F * static_cast<float>(t * 10 + k) - 0.02F;
    }
  }
  return model;
}

bool parse(const std::string& text, std::string& error) {
  auto out = std::make_unique<perception::LegModel>();
  return parse_leg_model(text, "m.txt", *out, error);
}

// Rewrites the checksum so that a deliberate change is judged on its content, not on the checksum.
std::string with_checksum(std::string text) {
  const std::size_t at = text.rfind("checksum ");
  text.resize(at);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a64(text)));
  return text + "checksum " + hex + "\n";
}

TEST(LegModelFile, WhatIsWrittenIsReadBackExactly) {
  const auto model = small_model();
  const std::string text = format_leg_model(*model, "a test model\nsecond line");
  EXPECT_EQ(text.rfind("# a test model\n# second line\n", 0), 0U);
  auto back = std::make_unique<perception::LegModel>();
  std::string error;
  ASSERT_TRUE(parse_leg_model(text, "m.txt", *back, error)) << error;
  EXPECT_EQ(back->tree_count, model->tree_count);
  EXPECT_EQ(back->bias, model->bias);
  EXPECT_EQ(back->version, kFormatVersion);
  for (std::size_t t = 0; t < model->tree_count; ++t) {
    EXPECT_EQ(back->trees[t].feature, model->trees[t].feature);
    EXPECT_EQ(back->trees[t].threshold, model->trees[t].threshold);
    EXPECT_EQ(back->trees[t].leaf, model->trees[t].leaf);
  }
}

TEST(LegModelFile, AChangedByteIsAChecksumMismatch) {
  std::string text = format_leg_model(*small_model(), "");
  const std::size_t at = text.find("bias -0.75");
  text[at + 6] = '8';
  std::string error;
  EXPECT_FALSE(parse(text, error));
  EXPECT_NE(error.find("checksum mismatch"), std::string::npos) << error;
  EXPECT_EQ(error.rfind("m.txt:", 0), 0U) << error;
}

TEST(LegModelFile, ACutFileHasNoChecksumLine) {
  const std::string text = format_leg_model(*small_model(), "");
  std::string error;
  EXPECT_FALSE(parse(text.substr(0, text.size() / 2), error));
  EXPECT_NE(error.find("checksum"), std::string::npos) << error;
}

TEST(LegModelFile, ContentErrorsNameTheLine) {
  const std::string good = format_leg_model(*small_model(), "");
  struct Case {
    std::string from, to, message;
  };
  const Case cases[] = {
      {"robogame-leg-model 1", "robogame-leg-model 2", "format version 2"},
      {"features point_count", "features points", "features differ"},
      {"trees 3", "trees 4", "declares 4 trees"},
      {"trees 3", "trees 0", "trees N"},
      {"bias -0.75", "bias x", "bias NUMBER"},
      {"tree 0 ", "tree 99 ", "feature index '99'"},
      {"tree 0 ", "tree 0 0.1 ", "values"},
      {"trees 3\n", "trees 3\nsplit 1\n", "unknown item 'split'"},
  };
  for (const Case& c : cases) {
    std::string text = good;
    const std::size_t at = text.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.from;
    text.replace(at, c.from.size(), c.to);
    std::string error;
    EXPECT_FALSE(parse(with_checksum(text), error)) << c.to;
    EXPECT_NE(error.find(c.message), std::string::npos) << c.to << ": " << error;
    EXPECT_EQ(error.rfind("m.txt:", 0), 0U) << error;
  }
}

TEST(LegModelFile, AMissingFileOrADirectoryIsAClearError) {
  auto out = std::make_unique<perception::LegModel>();
  std::string error;
  EXPECT_FALSE(load_leg_model("/nonexistent/leg_model.txt", *out, error));
  EXPECT_NE(error.find("cannot read leg model /nonexistent/leg_model.txt"), std::string::npos) << error;
  EXPECT_FALSE(load_leg_model(std::filesystem::temp_directory_path().string(), *out, error));
  EXPECT_NE(error.find("not a regular file"), std::string::npos) << error;
}

TEST(LegModelFile, TheShippedFileIsTheBuiltInModel) {
  auto shipped = std::make_unique<perception::LegModel>();
  std::string error;
  ASSERT_TRUE(load_leg_model(std::string(ROBOGAME_SOURCE_DIR) + "/config/leg_model.txt", *shipped, error))
      << error;
  const perception::LegModel& builtin = builtin_leg_model();
  EXPECT_GE(builtin.tree_count, 50);
  ASSERT_EQ(builtin.tree_count, shipped->tree_count);
  for (std::size_t t = 0; t < builtin.tree_count; ++t) {
    EXPECT_EQ(builtin.trees[t].leaf, shipped->trees[t].leaf);
  }
  EXPECT_EQ(builtin_leg_model_checksum().size(), 16U);
}

}  // namespace
}  // namespace robogame::leg_model
