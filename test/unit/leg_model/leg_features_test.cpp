// The leg classifier's segment features on shapes whose answers are known.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "firmware/core/angles.hpp"
#include "firmware/core/fixed_vector.hpp"
#include "firmware/perception/leg_detector.hpp"
#include "firmware/perception/leg_model.hpp"

namespace robogame::perception {
namespace {

float feature(const LegFeatures& f, LegFeature which) {
  return f[static_cast<std::size_t>(which)];
}

// Returns as the laser would see the front of a circle of `radius` centred `range` ahead: one point per
// 0.35 degree beam that hits it.
void circle_front(double range, double radius, core::IFixedVector<ScanPoint>& points) {
  const double step = 0.00613592;
  std::uint16_t beam = 100;
  for (double a = -0.5; a <= 0.5; a += step, ++beam) {
    // Ray from the origin at angle a against the circle at (range, 0).
    const double b = range * std::cos(a);
    const double disc = b * b - (range * range - radius * radius);
    if (disc < 0.0) {
      continue;
    }
    const double r = b - std::sqrt(disc);
    (void)points.push_back({{r * std::cos(a), r * std::sin(a)}, static_cast<float>(r), beam});
  }
}

TEST(LegFeatures, ACircleGivesItsRadiusAndNoResidual) {
  core::FixedVector<ScanPoint, 512> points;
  circle_front(1.5, 0.06, points);
  ASSERT_GE(points.size(), 10U);
  const LegFeatures f = compute_leg_features(points.span(), 0, points.size() - 1, 1);
  EXPECT_NEAR(feature(f, LegFeature::kRadius), 0.06, 0.003);
  EXPECT_LT(feature(f, LegFeature::kCircularity), 1e-4);
  EXPECT_GT(feature(f, LegFeature::kLinearity), 0.005);  // an arc is not a line
  EXPECT_NEAR(feature(f, LegFeature::kRange), 1.5 - 0.06 * 0.7, 0.03);
  EXPECT_EQ(feature(f, LegFeature::kPointCount), static_cast<float>(points.size()));
  // Nothing beside it: both jumps and both context distances are at their caps.
  EXPECT_FLOAT_EQ(feature(f, LegFeature::kJumpBefore), static_cast<float>(kMaxJump));
  EXPECT_FLOAT_EQ(feature(f, LegFeature::kJumpAfter), static_cast<float>(kMaxJump));
  EXPECT_FLOAT_EQ(feature(f, LegFeature::kNearestReturn), static_cast<float>(kMaxJump));
  // Menger curvature of points on a circle is 1 / radius.
  EXPECT_NEAR(feature(f, LegFeature::kMeanCurvature), 1.0 / 0.06, 1.0);
}

TEST(LegFeatures, AStraightRunIsALineWithTheRadiusAtItsCap) {
  core::FixedVector<ScanPoint, 64> points;
  for (std::uint16_t i = 0; i < 20; ++i) {
    const core::Vec2 p{2.0, -0.1 + 0.01 * i};
    (void)points.push_back({p, static_cast<float>(p.norm()), static_cast<std::uint16_t>(200 + i)});
  }
  const LegFeatures f = compute_leg_features(points.span(), 0, points.size() - 1, 1);
  EXPECT_LT(feature(f, LegFeature::kLinearity), 1e-6);
  EXPECT_FLOAT_EQ(feature(f, LegFeature::kRadius), static_cast<float>(kMaxFittedRadius));
  EXPECT_NEAR(feature(f, LegFeature::kWidth), 0.19, 1e-6);
  EXPECT_NEAR(feature(f, LegFeature::kBoundaryLength), 0.19, 1e-6);
  EXPECT_NEAR(feature(f, LegFeature::kBoundaryRegularity), 0.0, 1e-6);
  EXPECT_NEAR(feature(f, LegFeature::kArcMean), core::kPi, 1e-6);
}

TEST(LegFeatures, JumpsAndContextSeeTheNeighbours) {
  // A closer return right before the segment (it is partly hidden) and a wall 0.3 m behind it.
  core::FixedVector<ScanPoint, 64> points;
  (void)points.push_back({{1.0, -0.05}, 1.0F, 9});
  for (std::uint16_t i = 0; i < 5; ++i) {
    const core::Vec2 p{1.5, -0.02 + 0.01 * i};
    (void)points.push_back({p, static_cast<float>(p.norm()), static_cast<std::uint16_t>(10 + i)});
  }
  (void)points.push_back({{1.8, 0.04}, 1.8F, 40});  // 25 beams later: not a neighbour for the jump
  const LegFeatures f = compute_leg_features(points.span(), 1, 5, 1);
  EXPECT_NEAR(feature(f, LegFeature::kJumpBefore), 1.0 - points[1].range, 1e-5);
  EXPECT_FLOAT_EQ(feature(f, LegFeature::kJumpAfter), static_cast<float>(kMaxJump));
  EXPECT_NEAR(feature(f, LegFeature::kNearestReturn), core::distance({1.5, 0.0}, {1.8, 0.04}), 1e-5);
  EXPECT_NEAR(feature(f, LegFeature::kClearance), core::distance({1.5, 0.0}, {1.0, -0.05}), 1e-5);
}

TEST(LegModel, TreesAreWalkedByThresholdAndSummedOnTheBias) {
  auto model = std::make_unique<LegModel>();
  model->bias = -1.0F;
  model->tree_count = 2;
  for (LegTree& tree : model->trees) {
    tree.threshold.fill(std::numeric_limits<float>::infinity());  // every node sends left
  }
  // Tree 0 splits on the width at the root (right branch when wider than 0.1 m), then goes left.
  model->trees[0].feature[0] = static_cast<std::uint8_t>(LegFeature::kWidth);
  model->trees[0].threshold[0] = 0.1F;
  model->trees[0].leaf[0] = 0.5F;                   // left, left, left
  model->trees[0].leaf[kLegTreeLeaves / 2] = 2.0F;  // right, then left all the way down
  model->trees[1].leaf[0] = 0.25F;
  LegFeatures narrow{};
  narrow[static_cast<std::size_t>(LegFeature::kWidth)] = 0.05F;
  LegFeatures wide = narrow;
  wide[static_cast<std::size_t>(LegFeature::kWidth)] = 0.15F;
  EXPECT_DOUBLE_EQ(leg_log_odds(*model, narrow), -1.0 + 0.5 + 0.25);
  EXPECT_DOUBLE_EQ(leg_log_odds(*model, wide), -1.0 + 2.0 + 0.25);
  EXPECT_DOUBLE_EQ(probability_of(0.0), 0.5);
  EXPECT_DOUBLE_EQ(leg_log_odds(LegModel{}, wide), 0.0);
}

}  // namespace
}  // namespace robogame::perception
