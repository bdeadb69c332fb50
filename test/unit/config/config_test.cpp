#include <gtest/gtest.h>

#include "app/config/config.hpp"
#include "test/support/config_errors.hpp"

namespace robogame::config {
namespace {

using test::expect_no_errors;
using test::has_error;

TEST(Config, ShippedFileIsValid) {
  const LoadResult r = load_config_file(ROBOGAME_SHIPPED_CONFIG);
  expect_no_errors(r, "robogame.toml");
  EXPECT_DOUBLE_EQ(r.config.loop.rate_hz, 50.0);
  EXPECT_EQ(r.config.robot.model, "robotino3");
}

// The shipped file is the robot's: its loop thread must run SCHED_FIFO, and a refusal must end the service
// rather than let it play under SCHED_OTHER; the code's defaults (simulator, tests) ask for neither.
TEST(Config, TheShippedFileRequiresRealTimeForTheLoopAndTheDefaultsDoNot) {
  const LoadResult r = load_config_file(ROBOGAME_SHIPPED_CONFIG);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r.config.loop.realtime);
  EXPECT_TRUE(r.config.loop.realtime_required);
  EXPECT_FALSE(LoopConfig{}.realtime);
  EXPECT_FALSE(LoopConfig{}.realtime_required);
  EXPECT_TRUE(has_error(load_config_text("[loop]\nrealtime = false\nrealtime_required = true\n", "t"),
                        "loop.realtime_required", "needs realtime = true"));
}

TEST(Config, EmptyTextGivesDefaults) {
  const LoadResult r = load_config_text("", "empty");
  EXPECT_TRUE(r.ok());
  EXPECT_DOUBLE_EQ(r.config.loop.rate_hz, LoopConfig{}.rate_hz);
}

TEST(Config, ReportsEveryErrorNotOnlyTheFirst) {
  const LoadResult r = load_config_text(R"(
[loop]
rate_hz = true
health_interval_s = 0.0
[log]
level = "loud"
[safety]
laser_timeout_s = 7
[extra]
x = 1
)",
                                        "t");
  EXPECT_EQ(r.errors.size(), 5U);
  EXPECT_TRUE(has_error(r, "loop.rate_hz", "expected a number, got a boolean"));
  EXPECT_TRUE(has_error(r, "loop.health_interval_s", "out of range"));
  EXPECT_TRUE(has_error(r, "log.level", "\"loud\" is not allowed"));
  EXPECT_TRUE(has_error(r, "safety.laser_timeout_s", "out of range: allowed 0.05 to 2"));
  EXPECT_TRUE(has_error(r, "extra", "unknown key"));
  // Bad values fall back to defaults, so the rest of the configuration is still usable.
  EXPECT_DOUBLE_EQ(r.config.loop.rate_hz, LoopConfig{}.rate_hz);
}

TEST(Config, ErrorsCarryLineNumbers) {
  const LoadResult r = load_config_text("[loop]\n\nrate_hz = -3\n", "t");
  ASSERT_EQ(r.errors.size(), 1U);
  EXPECT_EQ(r.errors[0].line, 3U);
  EXPECT_EQ(format_error("f.toml", r.errors[0]),
            "f.toml:3: loop.rate_hz: -3 is out of range: allowed 1 to 1000");
}

TEST(Config, UnknownNestedKeyIsNamedWithFullPath) {
  const LoadResult r = load_config_text("[robot]\nmodel = \"robotino2\"\n[robot.extra]\nspeed = 2\n", "t");
  EXPECT_TRUE(has_error(r, "robot.extra", "unknown key"));
}

// The control server binds its socket at [control] socket; naming the database there used to delete it.
TEST(Config, ControlSocketNamingTheDatabaseIsRefusedNamingBothKeys) {
  const auto r = config::load_config_text(
      "[store]\npath = \"/var/lib/robogame/robogame.db\"\n"
      "[control]\nsocket = \"/var/lib/robogame//robogame.db\"\n",
      "test");
  ASSERT_EQ(r.errors.size(), 1U);
  EXPECT_TRUE(has_error(r, "control.socket", "is also store.path, the database")) << r.errors[0].message;
  EXPECT_EQ(r.errors[0].line, 4U);
  const auto lock = config::load_config_text(
      "[store]\npath = \"/tmp/x.db\"\n[control]\nsocket = \"/tmp/x.db.lock\"\n", "test");
  EXPECT_TRUE(has_error(lock, "control.socket", "is also store.path's lock file (.lock)"));
  expect_no_errors(config::load_config_text(
                       "[store]\npath = \"/tmp/x.db\"\n[control]\nsocket = \"/tmp/x.sock\"\n", "test"),
                   "test");
}

// Checked by --check-config, not found only when the server binds or a C call cuts the string short.
TEST(Config, ControlSocketPathOver107BytesAndNulInAStringAreErrors) {
  const std::string long_path = "/" + std::string(107, 'x');
  EXPECT_TRUE(has_error(config::load_config_text("[control]\nsocket = \"" + long_path + "\"\n", "test"),
                        "control.socket", "is 108 bytes long; a unix socket path has at most 107"));
  expect_no_errors(
      config::load_config_text("[control]\nsocket = \"" + long_path.substr(0, 107) + "\"\n", "test"), "test");
  EXPECT_TRUE(has_error(config::load_config_text("[store]\npath = \"/tmp/a\\u0000b\"\n", "test"),
                        "store.path", "contains a NUL character"));
}

TEST(Config, RobotPresetAndOverride) {
  const LoadResult r = load_config_text("[robot]\nmodel = \"robotino2\"\nwheel_radius_m = 0.04\n", "t");
  ASSERT_TRUE(r.ok());
  EXPECT_DOUBLE_EQ(r.config.robot.base_radius_m, 0.13);
  EXPECT_DOUBLE_EQ(r.config.robot.gear_ratio, 16.0);
  EXPECT_DOUBLE_EQ(r.config.robot.wheel_radius_m, 0.04);
}

TEST(Config, PsiRuleAndItsSuccessBandAreRead) {
  const LoadResult d = load_config_text("", "t");
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d.config.controller.game.psi_rule, game::PsiRule::kPaper);
  const LoadResult r = load_config_text(
      "[game]\npsi_rule = \"success_band\"\nsuccess_band_low = 0.3\nsuccess_band_high = 0.7\n"
      "success_band_step = 0.05\n",
      "t");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.config.controller.game.psi_rule, game::PsiRule::kSuccessBand);
  EXPECT_FLOAT_EQ(r.config.controller.game.success_band_low, 0.3F);
  EXPECT_FLOAT_EQ(r.config.controller.game.success_band_high, 0.7F);
  EXPECT_FLOAT_EQ(r.config.controller.game.success_band_step, 0.05F);
  EXPECT_TRUE(has_error(load_config_text("[game]\npsi_rule = \"fastest\"\n", "t"), "game.psi_rule"));
  EXPECT_TRUE(has_error(load_config_text("[game]\nsuccess_band_low = 0.8\nsuccess_band_high = 0.4\n", "t"),
                        "game.success_band_high"));
}

TEST(Config, TheAdaptiveStepsOfBothRulesAreReadAndChecked) {
  const LoadResult r = load_config_text(
      "[game]\npsi_rule = \"adaptive_rate\"\nsuccess_band_step_max = 0.3\nsuccess_band_grow = 1.5\n"
      "success_band_shrink = 0.6\nadaptive_rate_min = 12\nadaptive_rate_max = 70\nadaptive_grow = 1.8\n"
      "adaptive_shrink = 0.8\nadaptive_tolerance = 0.3\nrecent_average_weight = 0.25\n",
      "t");
  ASSERT_TRUE(r.ok());
  const game::GameParams& g = r.config.controller.game;
  EXPECT_EQ(g.psi_rule, game::PsiRule::kAdaptiveRate);
  EXPECT_FLOAT_EQ(g.success_band_step_max, 0.3F);
  EXPECT_FLOAT_EQ(g.success_band_grow, 1.5F);
  EXPECT_FLOAT_EQ(g.success_band_shrink, 0.6F);
  EXPECT_FLOAT_EQ(g.adaptive_rate_min, 12.0F);
  EXPECT_FLOAT_EQ(g.adaptive_rate_max, 70.0F);
  EXPECT_FLOAT_EQ(g.adaptive_grow, 1.8F);
  EXPECT_FLOAT_EQ(g.adaptive_shrink, 0.8F);
  EXPECT_FLOAT_EQ(g.adaptive_tolerance, 0.3F);
  EXPECT_FLOAT_EQ(g.recent_average_weight, 0.25F);
  // A cap below the smallest step, a rate range upside down, a factor that would shrink a growing step.
  EXPECT_TRUE(
      has_error(load_config_text("[game]\nsuccess_band_step = 0.2\nsuccess_band_step_max = 0.1\n", "t"),
                "game.success_band_step_max"));
  EXPECT_TRUE(has_error(load_config_text("[game]\nadaptive_rate_min = 50\nadaptive_rate_max = 20\n", "t"),
                        "game.adaptive_rate_max"));
  EXPECT_TRUE(
      has_error(load_config_text("[game]\nsuccess_band_grow = 0.5\n", "t"), "game.success_band_grow"));
  EXPECT_TRUE(has_error(load_config_text("[game]\nadaptive_shrink = 1.5\n", "t"), "game.adaptive_shrink"));
}

TEST(Config, SyntaxErrorIsReported) {
  const LoadResult r = load_config_text("[loop\nrate_hz = 3\n", "t");
  ASSERT_EQ(r.errors.size(), 1U);
  EXPECT_EQ(r.errors[0].key, "<syntax>");
  EXPECT_EQ(r.errors[0].line, 1U);
}

TEST(Config, IntegerWhereNumberExpectedIsAccepted) {
  const LoadResult r = load_config_text("[loop]\nrate_hz = 100\n", "t");
  ASSERT_TRUE(r.ok());
  EXPECT_DOUBLE_EQ(r.config.loop.rate_hz, 100.0);
}

TEST(Config, LaserSectionIsRead) {
  const LoadResult r = load_config_text(
      "[laser]\ndevice = \"/dev/serial/by-id/urg\"\ncluster = 3\nscan_timeout_s = "
      "0.5\n[devices]\nreopen_max_s = 2.0\n",
      "t");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.config.laser.device, "/dev/serial/by-id/urg");
  EXPECT_EQ(r.config.laser.cluster, 3);
  EXPECT_EQ(r.config.laser.scan_timeout, core::from_seconds(0.5));
  EXPECT_FALSE(load_config_text("[laser]\ncluster = 0\n", "t").ok());
}

TEST(Config, EveryDeviceReopensOnTheOneBackoffOfTheDevicesSection) {
  const LoadResult r = load_config_text("[devices]\nreopen_initial_s = 0.2\nreopen_max_s = 2.0\n", "t");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.config.devices.reopen_initial, core::from_seconds(0.2));
  EXPECT_EQ(r.config.devices.reopen_max, core::from_seconds(2.0));
  // The laser driver reopens its port on the same back-off as the drives and the cup.
  EXPECT_EQ(r.config.laser.backoff_initial, core::from_seconds(0.2));
  EXPECT_EQ(r.config.laser.backoff_max, core::from_seconds(2.0));
  const LoadResult d = load_config_text("", "t");
  EXPECT_EQ(d.config.laser.backoff_initial, d.config.devices.reopen_initial);
  EXPECT_EQ(d.config.laser.backoff_max, d.config.devices.reopen_max);
  EXPECT_FALSE(load_config_text("[devices]\nreopen_initial_s = 2.0\nreopen_max_s = 1.0\n", "t").ok());
  // The laser's own keys of an older file are refused with where they went, one error each.
  const LoadResult old = load_config_text("[laser]\nbackoff_max_s = 2.0\n", "t");
  ASSERT_EQ(old.errors.size(), 1U);
  EXPECT_EQ(old.errors[0].key, "laser.backoff_max_s");
  EXPECT_NE(old.errors[0].message.find("[devices] reopen_max_s"), std::string::npos) << old.errors[0].message;
}

// One judge per fact (issue 16): the drive bus no longer judges the TPDO1s' age besides the core's
// drives_timeout_s; a file that still sets the bus's key is told where the one threshold is.
TEST(Config, TheDriveBusTpdoTimeoutIsRefusedNamingTheCoresTimeout) {
  const LoadResult old = load_config_text("[drives]\ntpdo_timeout_s = 0.1\n", "t");
  ASSERT_EQ(old.errors.size(), 1U);
  EXPECT_EQ(old.errors[0].key, "drives.tpdo_timeout_s");
  EXPECT_NE(old.errors[0].message.find("[safety] drives_timeout_s"), std::string::npos)
      << old.errors[0].message;
}

// One judge per fact (issue 16): the laser driver no longer has a staleness threshold of its own, which
// masked the core's laser_timeout_s; a file that still sets it is told where the one threshold is.
TEST(Config, TheLaserDriversOwnStalenessKeyIsRefusedNamingTheCoresTimeout) {
  const LoadResult old = load_config_text("[laser]\nstale_after_s = 0.25\n", "t");
  ASSERT_EQ(old.errors.size(), 1U);
  EXPECT_EQ(old.errors[0].key, "laser.stale_after_s");
  EXPECT_NE(old.errors[0].message.find("[safety] laser_timeout_s"), std::string::npos)
      << old.errors[0].message;
  const LoadResult core = load_config_text("[safety]\nlaser_timeout_s = 0.6\n", "t");
  EXPECT_TRUE(core.ok());
  EXPECT_EQ(core.config.controller.laser_timeout, core::from_seconds(0.6));
}

TEST(Config, PerceptionSectionIsReadAndChecked) {
  const LoadResult r = load_config_text(
      "[perception]\nlaser_x_m = 0.12\nlaser_heading_deg = 90\n"
      "[perception.tracker]\nconfirm_hits = 5\n"
      "[perception.tracker.kalman]\nsigma_acceleration = 3\nturn_rate_smoothing = 0.25\n"
      "[perception.tracker.gait]\nenabled = false\nstep_length = 0.7\n"
      "[perception.static_map]\nenabled = false\n",
      "t");
  expect_no_errors(r, "t");
  const perception::Params& p = r.config.controller.perception;
  EXPECT_DOUBLE_EQ(p.laser_mount.position.x, 0.12);
  EXPECT_NEAR(p.laser_mount.heading, core::kPi / 2, 1e-12);
  EXPECT_EQ(p.tracker.confirm_hits, 5);
  EXPECT_DOUBLE_EQ(p.tracker.kalman.sigma_acceleration, 3.0);
  EXPECT_DOUBLE_EQ(p.tracker.kalman.turn_rate_smoothing, 0.25);
  EXPECT_FALSE(p.tracker.gait.enabled);
  EXPECT_DOUBLE_EQ(p.tracker.gait.step_length, 0.7);
  EXPECT_FALSE(p.static_map.enabled);
  EXPECT_DOUBLE_EQ(p.tracker.gate_base, perception::TrackerParams{}.gate_base);  // untouched: default

  const LoadResult renamed =
      load_config_text("[perception.static_map]\nplayer_static_max_speed = 0.3\n", "t");
  ASSERT_EQ(renamed.errors.size(), 1U);  // named once, with its new name, not also as unknown
  EXPECT_TRUE(
      has_error(renamed, "perception.static_map.player_static_max_speed", "standing_static_max_speed"));
  EXPECT_TRUE(has_error(load_config_text("[perception.tracker]\nconfirm_min_straightness = 1.5\n", "t"),
                        "perception.tracker.confirm_min_straightness", ""));
  EXPECT_TRUE(has_error(load_config_text("[perception.tracker]\ngate_base = 1.0\ngate_max = 0.5\n", "t"),
                        "perception.tracker.gate_base", "gate_max"));
  EXPECT_TRUE(has_error(load_config_text("[perception.static_map]\nstatic_score = 30\nmax_score = 20\n", "t"),
                        "perception.static_map.max_score", "static_score"));
  EXPECT_TRUE(has_error(load_config_text("[perception.legs]\niav_mean_min = 2.9\n", "t"),
                        "perception.legs.iav_mean_min", "iav_mean_max"));
  EXPECT_TRUE(has_error(load_config_text("[perception.tracker.gait]\nstep_length = 0\n", "t"),
                        "perception.tracker.gait.step_length", ""));
  EXPECT_TRUE(has_error(load_config_text("[perception.tracker.kalman]\nsigma_acc = 3\n", "t"),
                        "perception.tracker.kalman.sigma_acc", ""));
}

TEST(Config, ShippedPerceptionSectionHoldsTheCodeDefaults) {
  // config/robogame.toml documents every key with its value; a default changed in params.hpp but not
  // there (or the reverse) fails here.
  const LoadResult shipped = load_config_file(ROBOGAME_SHIPPED_CONFIG);
  ASSERT_TRUE(shipped.ok());
  const perception::Params& p = shipped.config.controller.perception;
  const perception::Params d;
  EXPECT_EQ(p.segmentation, d.segmentation);
  EXPECT_EQ(p.legs, d.legs);
  EXPECT_EQ(p.tracker, d.tracker);
  EXPECT_EQ(p.static_map, d.static_map);
  EXPECT_EQ(p.player, d.player);
  EXPECT_EQ(p.ego_motion, d.ego_motion);
  EXPECT_DOUBLE_EQ(p.laser_mount.position.x, d.laser_mount.position.x);
  EXPECT_DOUBLE_EQ(p.laser_mount.position.y, d.laser_mount.position.y);
  EXPECT_DOUBLE_EQ(p.laser_mount.heading, d.laser_mount.heading);
}

TEST(Config, RigidPairKeysAreRangeChecked) {
  perception::Params p;
  const std::vector<std::string> good{"tracker.rigid_pair_evidence=2", "tracker.rigid_pair_max_change=0",
                                      "tracker.rigid_pair_min_speed=0.5"};
  EXPECT_TRUE(apply_perception_overrides(good, p).empty());
  EXPECT_DOUBLE_EQ(p.tracker.rigid_pair_evidence, 2.0);
  EXPECT_DOUBLE_EQ(p.tracker.rigid_pair_max_change, 0.0);
  EXPECT_DOUBLE_EQ(p.tracker.rigid_pair_min_speed, 0.5);
  for (const char* bad : {"tracker.rigid_pair_evidence=-1", "tracker.rigid_pair_max_change=0.3",
                          "tracker.rigid_pair_min_speed=6"}) {
    const std::vector<std::string> one{bad};
    const auto errors = apply_perception_overrides(one, p);
    ASSERT_EQ(errors.size(), 1U) << bad;
    EXPECT_EQ(errors[0].key.rfind("perception.tracker.rigid_pair_", 0), 0U) << errors[0].key;
  }
}

TEST(Config, PerceptionOverridesAreCheckedLikeTheFile) {
  perception::Params p;
  const std::vector<std::string> good{"tracker.kalman.sigma_acceleration=2.5", "static_map.enabled=false",
                                      "tracker.confirm_hits=4"};
  EXPECT_TRUE(apply_perception_overrides(good, p).empty());
  EXPECT_DOUBLE_EQ(p.tracker.kalman.sigma_acceleration, 2.5);
  EXPECT_FALSE(p.static_map.enabled);
  EXPECT_EQ(p.tracker.confirm_hits, 4);

  const std::vector<std::string> out_of_range{"tracker.confirm_min_straightness=2"};
  const auto e1 = apply_perception_overrides(out_of_range, p);
  ASSERT_EQ(e1.size(), 1U);
  EXPECT_EQ(e1[0].key, "perception.tracker.confirm_min_straightness");
  EXPECT_DOUBLE_EQ(p.tracker.confirm_min_straightness, perception::TrackerParams{}.confirm_min_straightness);

  const std::vector<std::string> unknown{"tracker.no_such_key=1"};
  const auto e2 = apply_perception_overrides(unknown, p);
  ASSERT_EQ(e2.size(), 1U);
  EXPECT_EQ(e2[0].key, "perception.tracker.no_such_key");

  const std::vector<std::string> malformed{"tracker.gate_base"};
  const auto e3 = apply_perception_overrides(malformed, p);
  ASSERT_EQ(e3.size(), 1U);
  EXPECT_EQ(e3[0].key, "<override>");
  const std::vector<std::string> not_a_value{"tracker.gate_base=fast"};
  EXPECT_FALSE(apply_perception_overrides(not_a_value, p).empty());
}

}  // namespace
}  // namespace robogame::config
