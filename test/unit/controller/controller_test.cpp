#include "firmware/controller/controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "firmware/core/angles.hpp"
#include "firmware/motion/kinematics.hpp"
#include "firmware/perception/tracker.hpp"
#include "test/support/alloc_counter.hpp"

namespace robogame::controller {
namespace {

Inputs fresh_inputs(core::TimePoint now) {
  Inputs in;
  in.now = now;
  in.laser = {true, now};
  in.drives = {true, now};
  in.cup = {true, now};
  return in;
}

TEST(Controller, FreshInputsGiveNoStopReason) {
  Controller c{ControllerParams{}};
  Outputs out;
  c.step(fresh_inputs(core::time_from_ns(1'000'000'000)), out);
  EXPECT_EQ(out.stop_reasons, kStopNone);
}

TEST(Controller, EachStaleInputStopsOnTheSameTick) {
  const ControllerParams params;
  Controller c{params};
  const core::TimePoint now = core::time_from_ns(10'000'000'000);
  Outputs out;

  Inputs in = fresh_inputs(now);
  in.laser.stamp = now - params.laser_timeout - core::Duration(1);
  c.step(in, out);
  EXPECT_EQ(out.stop_reasons, kStopLaserStale);
  EXPECT_EQ(out.command, core::Twist2{});

  in = fresh_inputs(now);
  in.drives.ok = false;
  c.step(in, out);
  EXPECT_EQ(out.stop_reasons, kStopDrivesStale);

  in = fresh_inputs(now);
  in.loop_overrun = true;
  c.step(in, out);
  EXPECT_EQ(out.stop_reasons, kStopLoopOverrun);
}

// The obstacles of a scan stay where they are in the world while the robot moves between scans: each
// tick they are the scan's points seen from the robot's current odometry pose.
TEST(Controller, ObstaclePointsStayPutInTheWorldBetweenScans) {
  const ControllerParams params;
  Controller c{params};
  core::LaserScan scan;
  scan.angle_min = -1.5;
  scan.angle_increment = 0.01;
  scan.count = 300;
  for (std::size_t i = 0; i < scan.count; ++i) {
    scan.ranges[i] = 1.5F + 0.5F * static_cast<float>(std::sin(0.05 * static_cast<double>(i)));
  }
  const core::Pose2 at_scan{1.0, -0.5, 0.7};
  core::TimePoint now = core::time_from_ns(1'000'000'000);
  scan.stamp = now;
  Inputs in = fresh_inputs(now);
  in.odometry = at_scan;
  in.new_scan = &scan;
  Outputs out;
  c.step(in, out);
  ASSERT_EQ(c.obstacles().size(), scan.count);

  const core::Pose2 later{1.3, -0.2, 1.1};
  now += core::from_seconds(0.02);
  in = fresh_inputs(now);
  in.odometry = later;
  c.step(in, out);
  ASSERT_EQ(c.obstacles().size(), scan.count);
  const core::Pose2& mount = params.perception.laser_mount;
  for (std::size_t i = 0; i < scan.count; ++i) {
    const core::Vec2 in_robot =
        mount.transform(core::unit_vector(scan.angle_of(i)) * static_cast<double>(scan.ranges[i]));
    const core::Vec2 expected = later.inverse_transform(at_scan.transform(in_robot));
    EXPECT_NEAR(c.obstacles()[i].x, expected.x, 1e-9);
    EXPECT_NEAR(c.obstacles()[i].y, expected.y, 1e-9);
  }
}

// A small world: the robot moves exactly as commanded (odometry = truth), the person is handed to the
// controller as a perception estimate, no obstacles.
class World {
 public:
  explicit World(const ControllerParams& params) : controller(params) {}

  void tick() {
    Inputs in = fresh_inputs(now);
    in.odometry = robot;
    in.ball_in_cup = ball_in_cup;
    in.player_id = 1;
    perception::PersonEstimate est;
    if (person_visible) {
      est.track_id = 1;
      est.position = person.position;
      est.velocity = person_velocity;
      est.heading = person.heading;
      est.stamp = now;
      in.person = &est;
    }
    controller.step(in, out);
    for (const game::GameEvent& e : out.events) {
      events.push_back(e);
    }
    robot = motion::integrate(robot, out.command, dt);
    person.position += person_velocity * dt;
    now += core::from_seconds(dt);
  }
  void run(double seconds) {
    const int n = static_cast<int>(seconds / dt + 0.5);
    for (int i = 0; i < n; ++i) {
      tick();
    }
  }
  // The person in the robot frame.
  core::Vec2 person_in_robot() const { return robot.inverse_transform(person.position); }
  // The robot in the person's frame.
  core::Vec2 robot_in_person() const { return person.inverse_transform(robot.position); }
  double distance() const { return core::distance(robot.position, person.position); }

  // Roam -> Approach -> ball picked up -> Avoid -> Evaluate.
  void play_until_evaluate() {
    run(6.0);
    ASSERT_EQ(out.telemetry.state, game::State::kApproach);
    ball_in_cup = false;
    run(0.2);
    ASSERT_EQ(out.telemetry.state, game::State::kAvoid);
    run(3.0);
    ASSERT_EQ(out.telemetry.state, game::State::kEvaluate);
  }

  Controller controller;
  Outputs out;
  std::vector<game::GameEvent> events;
  core::TimePoint now = core::time_from_ns(5'000'000'000);
  double dt = 0.02;
  core::Pose2 robot{0.0, 0.0, 0.0};
  core::Pose2 person{2.0, 0.0, core::kPi};  // 2 m ahead, facing the robot
  core::Vec2 person_velocity;
  bool person_visible = true;
  bool ball_in_cup = true;
};

ControllerParams with_initial_psi(float psi) {
  ControllerParams p;
  p.game.initial_psi = psi;  // new cases take it, so the whole game runs at this PSI
  return p;
}

TEST(Controller, ApproachesThePersonAndWaitsInFrontOfThem) {
  World w{ControllerParams{}};
  w.run(8.0);
  EXPECT_EQ(w.out.telemetry.state, game::State::kApproach);
  const core::Vec2 r = w.robot_in_person();
  EXPECT_NEAR(r.x, w.controller.params().game.approach_distance_m, 0.05);
  EXPECT_NEAR(r.y, 0.0, 0.05);
  EXPECT_NEAR(std::atan2(w.person_in_robot().y, w.person_in_robot().x), 0.0, 0.05);  // facing them
}

TEST(Controller, PsiZeroConvergesWithinHandReachInFrontOfThePerson) {
  World w{with_initial_psi(0.0F)};
  w.play_until_evaluate();
  EXPECT_GT(w.distance(), 1.0);  // Avoid took it away first
  w.run(15.0);
  ASSERT_EQ(w.out.telemetry.state, game::State::kEvaluate);
  EXPECT_EQ(w.out.telemetry.psi, 0.0F);
  const core::Vec2 r = w.robot_in_person();
  EXPECT_GT(r.x, 0.45);
  EXPECT_LT(r.x, 0.85);  // within hand reach (arm plus the cup's offset from the robot's centre)
  EXPECT_NEAR(r.y, 0.0, 0.1);
  EXPECT_LT(std::hypot(w.out.command.vx, w.out.command.vy), 0.02);  // settled
}

TEST(Controller, PsiOneRetreatsWhenThePersonAdvances) {
  World w{with_initial_psi(1.0F)};
  w.play_until_evaluate();
  w.run(8.0);
  const double settled = w.distance();
  EXPECT_GT(settled, 1.6);
  const core::Vec2 start = w.robot.position;
  // The person walks towards the robot at 0.4 m/s for 6 s.
  const core::Vec2 towards = (w.robot.position - w.person.position) / w.distance();
  w.person_velocity = towards * 0.4;
  w.person.heading = towards.angle();
  double closest = 1e9;
  for (int i = 0; i < 300; ++i) {
    w.tick();
    closest = std::min(closest, w.distance());
  }
  EXPECT_GT(closest, 0.85);                                 // never within reach
  EXPECT_GT((w.robot.position - start).dot(towards), 1.5);  // it really moved back, away from the person
}

TEST(Controller, AWholeGameReachesTheEventsTheTelemetryAndTheCaseBase) {
  World w{ControllerParams{}};
  w.play_until_evaluate();
  w.run(2.0);
  w.ball_in_cup = true;
  w.run(0.3);
  EXPECT_EQ(w.out.telemetry.state, game::State::kAvoid);
  EXPECT_TRUE(w.out.telemetry.avoid_ends_game);
  std::vector<game::EventKind> kinds;
  for (const game::GameEvent& e : w.events) {
    kinds.push_back(e.kind);
  }
  using K = game::EventKind;
  EXPECT_EQ(kinds, (std::vector<K>{K::kStateChanged, K::kGameStarted, K::kStateChanged, K::kStateChanged,
                                   K::kPeriodEnded, K::kCasesChanged, K::kGameEnded, K::kStateChanged}));
  EXPECT_GT(w.out.telemetry.transitions, 3U);
  cbr::CaseBase& cases = w.controller.case_base();
  ASSERT_GT(cases.size(), 0U);
  std::vector<cbr::CaseChange> changes(cases.size() + 4);
  const std::size_t n = cases.export_changes(changes);
  EXPECT_EQ(n, cases.size());
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(changes[i].kind, cbr::CaseChange::Kind::kUpsert);
    EXPECT_FLOAT_EQ(changes[i].value.psi, 0.7F);
    EXPECT_EQ(changes[i].value.player, 1U);
  }
}

TEST(Controller, StaleInputStopsAtOnceAndMotionRampsUpAfterwards) {
  const ControllerParams params;
  World w{params};
  w.play_until_evaluate();  // Evaluate at PSI 0.5, the robot about 2 m away, moving
  w.ball_in_cup = true;
  w.run(0.3);  // Avoid after the return: backing away
  ASSERT_GT(std::hypot(w.out.command.vx, w.out.command.vy), 0.1);
  Inputs in = fresh_inputs(w.now);
  in.odometry = w.robot;
  in.cup.ok = false;
  Outputs out;
  w.controller.step(in, out);
  EXPECT_EQ(out.stop_reasons, kStopCupStale);
  EXPECT_EQ(out.command, core::Twist2{});
  EXPECT_EQ(out.wheel_rpm, (motion::WheelSpeeds{0.0, 0.0, 0.0}));
  w.now += core::from_seconds(0.02);
  w.tick();
  EXPECT_EQ(w.out.stop_reasons, kStopNone);
  EXPECT_LE(std::hypot(w.out.command.vx, w.out.command.vy), params.limits.max_linear_accel * 0.02 + 1e-9);
}

TEST(Controller, BadOdometryAndTimeGoingBackwardsStop) {
  Controller c{ControllerParams{}};
  Outputs out;
  const core::TimePoint now = core::time_from_ns(3'000'000'000);
  Inputs in = fresh_inputs(now);
  in.odometry = core::Pose2{NAN, 0.0, 0.0};
  c.step(in, out);
  EXPECT_EQ(out.stop_reasons, kStopBadInput);
  in = fresh_inputs(now);
  c.step(in, out);
  EXPECT_EQ(out.stop_reasons, kStopNone);
  in = fresh_inputs(now - core::from_seconds(0.05));
  c.step(in, out);
  EXPECT_EQ(out.stop_reasons, kStopBadInput);
  EXPECT_EQ(out.command, core::Twist2{});
}

TEST(Controller, WheelSetpointsMatchTheCommandForTheConfiguredModel) {
  ControllerParams params;
  params.model = motion::robotino2();
  World w{params};
  w.run(3.0);
  const core::Twist2 back = motion::twist_from_wheels(motion::robotino2(), w.out.wheel_rpm);
  EXPECT_NEAR(back.vx, w.out.command.vx, 1e-9);
  EXPECT_NEAR(back.vy, w.out.command.vy, 1e-9);
  EXPECT_NEAR(back.omega, w.out.command.omega, 1e-9);
}

// A scan of a round room of radius 3 m with two legs 1.5 m ahead, for the tracker and obstacle path.
core::LaserScan room_scan(core::TimePoint stamp, double leg_x) {
  core::LaserScan s;
  s.stamp = stamp;
  s.angle_min = -2.08621;
  s.angle_increment = 0.00613592;
  s.count = 682;
  for (std::size_t i = 0; i < s.count; ++i) {
    const double a = s.angle_of(i);
    double r = 3.0;
    for (const double leg_y : {-0.12, 0.12}) {
      // A leg: circle of radius 0.06 m at (leg_x, leg_y).
      const core::Vec2 d = core::unit_vector(a);
      const core::Vec2 c{leg_x, leg_y};
      const double along = d.dot(c);
      const double across2 = c.squared_norm() - along * along;
      if (across2 < 0.06 * 0.06 && along > 0.0) {
        r = std::min(r, along - std::sqrt(0.06 * 0.06 - across2));
      }
    }
    s.ranges[i] = static_cast<float>(r);
  }
  return s;
}

TEST(Controller, TicksDoNotAllocateWithTheTrackerRunning) {
  auto cases = std::make_unique<cbr::CaseBaseStorage<2000>>();
  Controller c{ControllerParams{}, *cases};
  Outputs out;
  core::TimePoint now = core::time_from_ns(1'000'000'000);
  core::Pose2 robot;
  std::vector<core::LaserScan> scans;
  for (int i = 0; i < 40; ++i) {
    scans.push_back(room_scan(now, 1.5 + 0.01 * (i % 10)));
  }
  perception::PersonEstimate est;
  est.track_id = 4;
  est.position = {1.6, 0.0};
  est.heading = core::kPi;
  test::AllocationScope scope;
  for (int i = 0; i < 3000; ++i) {
    Inputs in = fresh_inputs(now);
    in.odometry = robot;
    in.ball_in_cup = (i < 500) || (i > 1500 && i < 2500);
    core::LaserScan& scan = scans[static_cast<std::size_t>(i / 5) % scans.size()];
    if (i % 5 == 0) {
      scan.stamp = now;
      in.new_scan = &scan;
    }
    if (i >= 300) {  // first the tracker's own person, then an injected one through a whole game
      est.stamp = now;
      in.person = &est;
    }
    c.step(in, out);
    robot = motion::integrate(robot, out.command, 0.02);
    now += core::from_seconds(0.02);
  }
  EXPECT_EQ(scope.allocations(), 0U);
  EXPECT_GT(c.game().counters().games_started, 0U);
  EXPECT_GT(c.tracker().counters().scans, 50U);
}

}  // namespace
}  // namespace robogame::controller
