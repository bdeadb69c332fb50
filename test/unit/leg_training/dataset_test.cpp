// The leg dataset refuses recordings it cannot learn from, naming the file (legs train, evaluate, dump).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "app/leg_training/dataset.hpp"

namespace robogame::leg_training {
namespace {

std::string folder_with(const std::string& name, const std::string& scans, const std::string& gt) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / name;
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "scans.csv") << scans;
  std::ofstream(dir / "gt.csv") << gt;
  return dir.string();
}

// What build_dataset throws for the recording. Returns the message ("" when it did not throw).
std::string refusal(const std::string& folder) {
  try {
    (void)build_dataset({simulated_recording(folder)}, perception::Params{}, LabelRules{}, false);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(LegDataset, ARecordingWithoutScansIsRefused) {
  const std::string folder = folder_with("dataset_no_scans", "# t,...\n", "");
  EXPECT_NE(refusal(folder).find(folder + "/scans.csv: no scan in the recording"), std::string::npos)
      << refusal(folder);
}

TEST(LegDataset, NonsenseGeometryAndDuplicateLabelsAreRefusedByLine) {
  const std::string scan = "1.0,0,0,-0.5,0.1,0.02,5.6,5,1,1,1,1,1\n";
  const std::string bad_scan = "1.1,0,0,-0.5,1e308,0.02,5.6,5,1,1,1,1,1\n";
  const std::string geometry = folder_with("dataset_geometry", scan + bad_scan, "");
  EXPECT_NE(refusal(geometry).find("scans.csv: line 2: angle increment 1e308"), std::string::npos)
      << refusal(geometry);
  const std::string labels = folder_with("dataset_labels", scan, "1.0,7,1,0\n1.0,7,1.2,0\n");
  EXPECT_NE(refusal(labels).find("gt.csv: line 2: id 7 at t 1.0 again"), std::string::npos)
      << refusal(labels);
  const std::string good = folder_with("dataset_good", scan, "1.0,7,1,0\n");
  EXPECT_EQ(refusal(good), "");
}

}  // namespace
}  // namespace robogame::leg_training
