// The rig's URG scene played from a laser CSV recording, read compressed from the repository's data.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "app/robogame-rig/emulators/urg/laser_csv_scene.hpp"

namespace robogame::rig {
namespace {

TEST(LaserCsvScene, PlaysTheCompressedDemoRecording) {
  LaserCsvScene scene;
  ASSERT_TRUE(
      scene.load(std::string(ROBOGAME_LASER_DATA_DIR) + "/demo_stationary_simple_environment_scans.csv.gz"))
      << scene.error();
  EXPECT_EQ(scene.scans(), 1265U);
  std::vector<std::uint32_t> ranges(UrgEmulator::kSteps, 0);
  scene.fill(0, ranges);
  // The recording covers +-90 deg: steps outside it have no return, some steps inside it do.
  EXPECT_EQ(ranges.front(), 0U);
  EXPECT_EQ(ranges.back(), 0U);
  EXPECT_GT(std::count_if(ranges.begin(), ranges.end(), [](std::uint32_t r) { return r > 0; }), 50);
  EXPECT_TRUE(std::all_of(ranges.begin(), ranges.end(), [](std::uint32_t r) { return r <= 5600; }));
}

TEST(LaserCsvScene, ATruncatedRecordingIsRefusedNamingTheFile) {
  const std::string whole =
      std::string(ROBOGAME_LASER_DATA_DIR) + "/demo_stationary_simple_environment_scans.csv.gz";
  const std::string cut = testing::TempDir() + "demo_cut.csv.gz";
  std::filesystem::copy_file(whole, cut, std::filesystem::copy_options::overwrite_existing);
  std::filesystem::resize_file(cut, 100000);
  LaserCsvScene scene;
  EXPECT_FALSE(scene.load(cut));
  std::filesystem::remove(cut);
  EXPECT_NE(scene.error().find(cut), std::string::npos) << scene.error();
  EXPECT_NE(scene.error().find("truncated or corrupt gzip data"), std::string::npos) << scene.error();
}

}  // namespace
}  // namespace robogame::rig
