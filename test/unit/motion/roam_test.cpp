#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "firmware/motion/envelope.hpp"
#include "firmware/motion/limits.hpp"
#include "firmware/motion/roam.hpp"

namespace robogame::motion {
namespace {

// Laser points (robot frame) of the walls of a square room [-h, h]^2 seen from pose.
std::vector<core::Vec2> scan_room(const core::Pose2& pose, double h) {
  std::vector<core::Vec2> pts;
  for (double a = -2.09; a <= 2.09; a += 0.025) {
    const core::Vec2 d = core::unit_vector(pose.heading + a);
    double t = 1e9;
    if (d.x > 1e-9)
      t = std::min(t, (h - pose.position.x) / d.x);
    if (d.x < -1e-9)
      t = std::min(t, (-h - pose.position.x) / d.x);
    if (d.y > 1e-9)
      t = std::min(t, (h - pose.position.y) / d.y);
    if (d.y < -1e-9)
      t = std::min(t, (-h - pose.position.y) / d.y);
    if (t <= 5.6) {
      pts.push_back(core::unit_vector(a) * t);
    }
  }
  return pts;
}

core::TimePoint at(double s) {
  return core::time_from_ns(static_cast<std::int64_t>(s * 1e9));
}

TEST(Roam, SameSeedSameWalkOtherSeedOtherWalk) {
  RoamParams p;
  p.seed = 42;
  Roamer a(p);
  Roamer b(p);
  p.seed = 43;
  Roamer c(p);
  const std::vector<core::Vec2> none;
  bool differ = false;
  for (int i = 0; i < 3000; ++i) {
    const core::Pose2 pose{0.0, 0.0, 0.01 * i};
    const core::Twist2 ta = a.step(pose, none, 0.28, at(0.02 * i));
    const core::Twist2 tb = b.step(pose, none, 0.28, at(0.02 * i));
    const core::Twist2 tc = c.step(pose, none, 0.28, at(0.02 * i));
    ASSERT_EQ(ta, tb);
    differ = differ || !(ta == tc);
  }
  EXPECT_TRUE(differ);
}

// Ten simulated minutes in a 5 m room: the robot keeps moving and never touches a wall.
TEST(Roam, WandersARoomWithoutTouchingTheWalls) {
  const double half = 2.5;
  const EnvelopeParams env;
  const MotionLimits limits;
  const OmniModel model = robotino3();
  RoamParams p;
  p.seed = 7;
  Roamer roamer(p);
  core::Pose2 pose{0.5, -0.3, 0.4};
  core::Twist2 cmd;
  double travelled = 0.0;
  double min_clearance = 1e9;
  const double dt = 0.02;
  for (int i = 0; i < 30000; ++i) {
    const std::vector<core::Vec2> pts = scan_room(pose, half);
    const core::Twist2 want = roamer.step(pose, pts, env.robot_radius_m + env.corridor_margin_m, at(i * dt));
    EnvelopeContext ctx;
    ctx.obstacles = pts;
    cmd = shape_command(limits, model, env, ctx, cmd, want, dt).twist;
    const core::Pose2 next = integrate(pose, cmd, dt);
    travelled += core::distance(next.position, pose.position);
    pose = next;
    min_clearance =
        std::min({min_clearance, half - std::abs(pose.position.x), half - std::abs(pose.position.y)});
  }
  EXPECT_GT(min_clearance, env.robot_radius_m);
  EXPECT_GT(travelled, 30.0);
}

// A robot that ended up with a table leg inside its margin, in a room's corner (found in the simulated
// lab: it backed there while playing, then roamed on the spot for hours): it must get out, touching nothing.
TEST(Roam, LeavesAPocketBetweenATableLegAndACorner) {
  const double half = 2.5;
  const EnvelopeParams env;
  const MotionLimits limits;
  const OmniModel model = robotino3();
  const core::Vec2 leg{half - 0.40, -half + 0.60};  // 0.26 m from the start: inside the 0.28 m swept disc
  const core::Vec2 start{half - 0.38, -half + 0.34};
  ASSERT_LT(core::distance(leg, start), env.robot_radius_m + env.corridor_margin_m);
  RoamParams p;
  p.seed = 5;
  Roamer roamer(p);
  core::Pose2 pose{start, -2.9};
  core::Twist2 cmd;
  double min_clearance = 1e9;
  double farthest = 0.0;
  const double dt = 0.02;
  for (int i = 0; i < 3000; ++i) {
    std::vector<core::Vec2> pts = scan_room(pose, half);
    // The leg is always an obstacle, as the blind memory keeps it when it leaves the laser's view.
    pts.push_back(pose.inverse_transform(leg));
    const core::Twist2 want = roamer.step(pose, pts, env.robot_radius_m + env.corridor_margin_m, at(i * dt));
    EnvelopeContext ctx;
    ctx.obstacles = pts;
    cmd = shape_command(limits, model, env, ctx, cmd, want, dt).twist;
    pose = integrate(pose, cmd, dt);
    farthest = std::max(farthest, core::distance(pose.position, start));
    min_clearance = std::min({min_clearance, half - std::abs(pose.position.x),
                              half - std::abs(pose.position.y), core::distance(pose.position, leg)});
  }
  EXPECT_GT(farthest, 1.0) << "still in the pocket after 60 s";
  EXPECT_GT(min_clearance, env.robot_radius_m);
}

}  // namespace
}  // namespace robogame::motion
