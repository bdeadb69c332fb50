// RecentPath: travel and path length over a track's latest positions.

#include <gtest/gtest.h>

#include "firmware/perception/recent_path.hpp"

namespace robogame::perception {
namespace {

TEST(RecentPath, TravelAndLengthCountOnlyTheLatestPositions) {
  RecentPath<8> path;
  path.reset({0.0, 0.0});
  EXPECT_DOUBLE_EQ(path.travel(5), 0.0);
  EXPECT_DOUBLE_EQ(path.length(5), 0.0);
  // Out 1 m east and back (a crooked start), then 3 m north in 1 m steps.
  path.add({1.0, 0.0});
  path.add({0.0, 0.0});
  for (int k = 1; k <= 3; ++k) {
    path.add({0.0, static_cast<double>(k)});
  }
  EXPECT_EQ(path.size(), 6U);
  EXPECT_DOUBLE_EQ(path.travel(6), 3.0);  // all six: from the start
  EXPECT_DOUBLE_EQ(path.length(6), 5.0);  // 1 + 1 + 3
  EXPECT_DOUBLE_EQ(path.travel(4), 3.0);  // the straight walk alone
  EXPECT_DOUBLE_EQ(path.length(4), 3.0);
  EXPECT_DOUBLE_EQ(path.travel(100), 3.0);  // a window larger than what is kept: all of it
}

TEST(RecentPath, ForgetsTheOldestBeyondItsCapacity) {
  RecentPath<4> path;
  path.reset({0.0, 0.0});
  for (int k = 1; k <= 9; ++k) {
    path.add({static_cast<double>(k), 0.0});
  }
  EXPECT_EQ(path.size(), 4U);
  EXPECT_DOUBLE_EQ(path.travel(10), 3.0);  // positions 6..9
  EXPECT_DOUBLE_EQ(path.length(10), 3.0);
  path.reset({5.0, 5.0});
  EXPECT_EQ(path.size(), 1U);
  EXPECT_DOUBLE_EQ(path.travel(4), 0.0);
}

}  // namespace
}  // namespace robogame::perception
