#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "firmware/core/angles.hpp"
#include "firmware/field/potential_field.hpp"

namespace robogame::field {
namespace {

// Hand reach measured from the person's centre to the robot's centre: an arm of about 0.6 m plus the cup's
// offset from the robot's centre. The safety envelope keeps the robot beyond 0.45 m.
constexpr double kHandReach = 0.85;
constexpr double kMinDistance = 0.45;

// The grid minimum of the field, in the person's frame.
core::Vec2 grid_minimum(const GaussianSet& set, const core::Pose2& person) {
  constexpr double kStep = 0.02;
  constexpr std::size_t kN = 400;
  const core::Vec2 origin = person.position - core::Vec2{4.0, 4.0};
  std::vector<double> values(kN * kN);
  EXPECT_TRUE(sample_grid(set, person, origin, kStep, kN, kN, values));
  std::size_t best = 0;
  for (std::size_t i = 1; i < values.size(); ++i) {
    if (values[i] < values[best]) {
      best = i;
    }
  }
  const core::Vec2 p =
      origin + core::Vec2{static_cast<double>(best % kN) * kStep, static_cast<double>(best / kN) * kStep};
  return person.inverse_transform(p);
}

TEST(Field, PsiZeroMinimumIsInFrontWithinHandReach) {
  const FieldParams params;
  for (const double heading : {0.0, 1.0, -2.5, 3.1}) {
    const core::Pose2 person{1.5, -0.7, heading};
    const core::Vec2 m = grid_minimum(interpolate(params, 0.0), person);
    EXPECT_GT(m.x, kMinDistance) << heading;
    EXPECT_LT(m.x, kHandReach) << heading;
    EXPECT_NEAR(m.y, 0.0, 0.03) << heading;
  }
}

TEST(Field, PsiOneMinimumIsAboutTwoMetresOutOfReach) {
  const FieldParams params;
  const core::Pose2 person{-0.3, 2.0, 0.7};
  const core::Vec2 m = grid_minimum(interpolate(params, 1.0), person);
  EXPECT_GT(m.x, 1.8);
  EXPECT_LT(m.x, 2.2);
  EXPECT_NEAR(m.y, 0.0, 0.03);
}

TEST(Field, MinimumMovesOutwardAsPsiGrows) {
  const FieldParams params;
  const core::Pose2 person{0.0, 0.0, 0.0};
  double previous = 0.0;
  for (double psi = 0.0; psi <= 1.0001; psi += 0.125) {
    const double x = grid_minimum(interpolate(params, psi), person).x;
    EXPECT_GT(x, previous) << psi;
    previous = x;
  }
}

TEST(Field, InterpolatesLinearlyAndClampsPsi) {
  FieldParams params;
  params.psi0[1] = {1.0, {0.0, 1.0}, 0.2, 0.4};
  params.psi1[1] = {3.0, {2.0, -1.0}, 0.6, 0.8};
  const GaussianSet mid = interpolate(params, 0.25);
  EXPECT_DOUBLE_EQ(mid[1].weight, 1.5);
  EXPECT_DOUBLE_EQ(mid[1].mean.x, 0.5);
  EXPECT_DOUBLE_EQ(mid[1].mean.y, 0.5);
  EXPECT_DOUBLE_EQ(mid[1].sigma_along, 0.3);
  EXPECT_DOUBLE_EQ(mid[1].sigma_across, 0.5);
  EXPECT_DOUBLE_EQ(interpolate(params, -3.0)[1].weight, 1.0);
  EXPECT_DOUBLE_EQ(interpolate(params, 7.0)[1].weight, 3.0);
  EXPECT_DOUBLE_EQ(interpolate(params, NAN)[1].weight, 2.0);
}

TEST(Field, AnalyticGradientMatchesFiniteDifferences) {
  const FieldParams params;
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::uniform_real_distribution<double> psi(0.0, 1.0);
  constexpr double h = 1e-6;
  for (int i = 0; i < 2000; ++i) {
    const GaussianSet set = interpolate(params, psi(rng));
    const core::Pose2 person{u(rng), u(rng), u(rng)};
    const core::Vec2 x{u(rng), u(rng)};
    const FieldSample s = evaluate(set, person, x);
    const double gx = (evaluate(set, person, x + core::Vec2{h, 0}).value -
                       evaluate(set, person, x - core::Vec2{h, 0}).value) /
                      (2 * h);
    const double gy = (evaluate(set, person, x + core::Vec2{0, h}).value -
                       evaluate(set, person, x - core::Vec2{0, h}).value) /
                      (2 * h);
    ASSERT_NEAR(s.gradient.x, gx, 1e-6) << i;
    ASSERT_NEAR(s.gradient.y, gy, 1e-6) << i;
  }
}

TEST(Field, FieldTurnsWithThePersonsHeading) {
  const FieldParams params;
  const GaussianSet set = interpolate(params, 0.6);
  const core::Pose2 a{0.5, 0.5, 0.0};
  const core::Pose2 b{0.5, 0.5, core::kPi / 2};
  for (const core::Vec2 local : {core::Vec2{1.0, 0.3}, core::Vec2{-0.4, 1.2}}) {
    EXPECT_NEAR(evaluate(set, a, a.transform(local)).value, evaluate(set, b, b.transform(local)).value,
                1e-12);
  }
}

TEST(Field, VelocityGoesDownhillAndSaturates) {
  FieldParams params;
  params.gain = 100.0;
  const GaussianSet set = interpolate(params, 0.0);
  const core::Pose2 person{0.0, 0.0, 0.0};
  const core::Vec2 x{1.5, 0.4};
  const core::Vec2 v = velocity(params, set, person, x);
  EXPECT_NEAR(v.norm(), params.max_speed, 1e-12);
  EXPECT_LT(v.dot(evaluate(set, person, x).gradient), 0.0);
  EXPECT_EQ(velocity(params, set, core::Pose2{NAN, 0.0, 0.0}, x), core::Vec2{});
}

// Plain gradient descent converges to the minimum in front of the person for PSI = 0 from anywhere in
// the front half plane within 2.5 m.
TEST(Field, DescentConvergesToTheMinimumForPsiZero) {
  const FieldParams params;
  const GaussianSet set = interpolate(params, 0.0);
  const core::Pose2 person{0.0, 0.0, 0.0};
  const core::Vec2 target = grid_minimum(set, person);
  for (const core::Vec2 start : {core::Vec2{2.5, 0.0}, core::Vec2{1.5, 1.5}, core::Vec2{0.4, -2.0}}) {
    core::Vec2 x = start;
    for (int i = 0; i < 3000; ++i) {
      x += velocity(params, set, person, x) * 0.02;
    }
    EXPECT_LT(core::distance(x, target), 0.03) << start.x << "," << start.y;
  }
}

TEST(Field, GridSamplingRejectsASmallBuffer) {
  std::vector<double> out(10, -1.0);
  const GaussianSet set = interpolate(FieldParams{}, 0.5);
  EXPECT_FALSE(sample_grid(set, {}, {}, 0.1, 4, 3, out));
  EXPECT_FALSE(sample_grid(set, {}, {}, 0.0, 2, 2, out));
  EXPECT_EQ(out[0], -1.0);
  EXPECT_TRUE(sample_grid(set, {}, {0.0, 0.0}, 0.1, 5, 2, out));
  EXPECT_DOUBLE_EQ(out[7], evaluate(set, {}, {0.2, 0.1}).value);
}

}  // namespace
}  // namespace robogame::field
