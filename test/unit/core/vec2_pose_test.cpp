#include <gtest/gtest.h>

#include "firmware/core/pose2.hpp"

namespace robogame::core {
namespace {

TEST(Vec2, ArithmeticAndProducts) {
  const Vec2 a{1.0, 2.0};
  const Vec2 b{3.0, -1.0};
  EXPECT_EQ(a + b, Vec2(4.0, 1.0));
  EXPECT_EQ(a - b, Vec2(-2.0, 3.0));
  EXPECT_EQ(a * 2.0, Vec2(2.0, 4.0));
  EXPECT_DOUBLE_EQ(a.dot(b), 1.0);
  EXPECT_DOUBLE_EQ(a.cross(b), -7.0);
  EXPECT_DOUBLE_EQ(Vec2(3.0, 4.0).norm(), 5.0);
}

TEST(Vec2, RotateQuarterTurn) {
  const Vec2 r = rotate({1.0, 0.0}, kPi / 2);
  EXPECT_NEAR(r.x, 0.0, 1e-12);
  EXPECT_NEAR(r.y, 1.0, 1e-12);
}

TEST(Pose2, TransformAndInverseRoundTrip) {
  const Pose2 robot{1.0, 2.0, kPi / 2};
  const Vec2 ahead = robot.transform({1.0, 0.0});  // one metre in front of a robot facing +y
  EXPECT_NEAR(ahead.x, 1.0, 1e-12);
  EXPECT_NEAR(ahead.y, 3.0, 1e-12);
  const Vec2 back = robot.inverse_transform(ahead);
  EXPECT_NEAR(back.x, 1.0, 1e-12);
  EXPECT_NEAR(back.y, 0.0, 1e-12);
}

TEST(Pose2, ComposeWithInverseIsIdentity) {
  const Pose2 p{0.3, -1.2, 2.5};
  const Pose2 id = p.compose(p.inverse());
  EXPECT_NEAR(id.position.x, 0.0, 1e-12);
  EXPECT_NEAR(id.position.y, 0.0, 1e-12);
  EXPECT_NEAR(id.heading, 0.0, 1e-12);
}

TEST(Pose2, RelativeExpressesOtherInOwnFrame) {
  const Pose2 robot{1.0, 1.0, kPi};
  const Pose2 person{0.0, 1.0, 0.0};  // one metre in front of the robot, facing it
  const Pose2 rel = robot.relative(person);
  EXPECT_NEAR(rel.position.x, 1.0, 1e-12);
  EXPECT_NEAR(rel.position.y, 0.0, 1e-12);
  EXPECT_NEAR(std::abs(rel.heading), kPi, 1e-12);
}

}  // namespace
}  // namespace robogame::core
