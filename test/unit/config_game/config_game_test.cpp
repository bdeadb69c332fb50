// The game core's sections of the configuration: [game], [cbr], [motion], [envelope], [roam], [field].

#include <gtest/gtest.h>

#include <cmath>

#include "app/config/config.hpp"
#include "test/support/config_errors.hpp"

namespace robogame::config {
namespace {

using test::expect_no_errors;
using test::has_error;

void expect_same_set(const field::GaussianSet& got, const field::GaussianSet& want) {
  for (std::size_t k = 0; k < field::kGaussians; ++k) {
    EXPECT_DOUBLE_EQ(got[k].weight, want[k].weight) << "term " << k;
    EXPECT_DOUBLE_EQ(got[k].mean.x, want[k].mean.x) << "term " << k;
    EXPECT_DOUBLE_EQ(got[k].mean.y, want[k].mean.y) << "term " << k;
    EXPECT_DOUBLE_EQ(got[k].sigma_along, want[k].sigma_along) << "term " << k;
    EXPECT_DOUBLE_EQ(got[k].sigma_across, want[k].sigma_across) << "term " << k;
  }
}

// The shipped file documents the defaults: loading it must give exactly the code's defaults, so the two
// cannot drift apart.
TEST(ConfigGame, ShippedFileStatesTheCodeDefaults) {
  const LoadResult r = load_config_file(ROBOGAME_SHIPPED_CONFIG);
  expect_no_errors(r, "robogame.toml");
  const controller::ControllerParams d;
  const controller::ControllerParams& c = r.config.controller;
  EXPECT_DOUBLE_EQ(c.game.avoid_duration_s, d.game.avoid_duration_s);
  EXPECT_DOUBLE_EQ(c.game.avoid_speed, d.game.avoid_speed);
  EXPECT_DOUBLE_EQ(c.game.evaluation_period_s, d.game.evaluation_period_s);
  EXPECT_FLOAT_EQ(c.game.initial_psi, d.game.initial_psi);
  EXPECT_EQ(c.game.learning_rate, d.game.learning_rate);
  EXPECT_EQ(c.game.new_case_takes_current_psi, d.game.new_case_takes_current_psi);
  EXPECT_DOUBLE_EQ(c.game.player_lost_timeout_s, d.game.player_lost_timeout_s);
  EXPECT_DOUBLE_EQ(c.game.person_confirm_s, d.game.person_confirm_s);
  EXPECT_DOUBLE_EQ(c.game.max_start_range_m, d.game.max_start_range_m);
  EXPECT_DOUBLE_EQ(c.game.cup_settle_s, d.game.cup_settle_s);
  EXPECT_DOUBLE_EQ(c.game.approach_distance_m, d.game.approach_distance_m);
  EXPECT_DOUBLE_EQ(c.game.approach_speed, d.game.approach_speed);
  EXPECT_DOUBLE_EQ(c.game.approach_gain, d.game.approach_gain);
  EXPECT_DOUBLE_EQ(c.game.detour_radius_m, d.game.detour_radius_m);
  EXPECT_DOUBLE_EQ(c.game.rest_after_game_s, d.game.rest_after_game_s);
  EXPECT_DOUBLE_EQ(c.game.face_gain, d.game.face_gain);
  EXPECT_DOUBLE_EQ(c.game.max_face_rate, d.game.max_face_rate);
  EXPECT_EQ(c.game.max_periods_per_game, d.game.max_periods_per_game);
  EXPECT_DOUBLE_EQ(c.game.approach_timeout_s, d.game.approach_timeout_s);
  EXPECT_DOUBLE_EQ(c.game.motion_view_rad, d.game.motion_view_rad);
  EXPECT_EQ(c.pass_over, d.pass_over);
  EXPECT_EQ(c.game.psi_rule, d.game.psi_rule);
  EXPECT_FLOAT_EQ(c.game.success_band_low, d.game.success_band_low);
  EXPECT_FLOAT_EQ(c.game.success_band_high, d.game.success_band_high);
  EXPECT_FLOAT_EQ(c.game.success_band_step, d.game.success_band_step);
  EXPECT_FLOAT_EQ(c.game.success_band_step_max, d.game.success_band_step_max);
  EXPECT_FLOAT_EQ(c.game.success_band_grow, d.game.success_band_grow);
  EXPECT_FLOAT_EQ(c.game.success_band_shrink, d.game.success_band_shrink);
  EXPECT_FLOAT_EQ(c.game.adaptive_rate_min, d.game.adaptive_rate_min);
  EXPECT_FLOAT_EQ(c.game.adaptive_rate_max, d.game.adaptive_rate_max);
  EXPECT_FLOAT_EQ(c.game.adaptive_grow, d.game.adaptive_grow);
  EXPECT_FLOAT_EQ(c.game.adaptive_shrink, d.game.adaptive_shrink);
  EXPECT_FLOAT_EQ(c.game.adaptive_tolerance, d.game.adaptive_tolerance);
  EXPECT_FLOAT_EQ(c.game.recent_average_weight, d.game.recent_average_weight);

  EXPECT_DOUBLE_EQ(c.cbr.position_radius_m, d.cbr.position_radius_m);
  EXPECT_DOUBLE_EQ(c.cbr.heading_radius_rad, d.cbr.heading_radius_rad);
  EXPECT_EQ(c.cbr.eviction_sample, d.cbr.eviction_sample);

  EXPECT_DOUBLE_EQ(c.limits.max_linear_speed, d.limits.max_linear_speed);
  EXPECT_DOUBLE_EQ(c.limits.max_angular_speed, d.limits.max_angular_speed);
  EXPECT_DOUBLE_EQ(c.limits.max_linear_accel, d.limits.max_linear_accel);
  EXPECT_DOUBLE_EQ(c.limits.max_angular_accel, d.limits.max_angular_accel);

  EXPECT_DOUBLE_EQ(c.envelope.robot_radius_m, d.envelope.robot_radius_m);
  EXPECT_DOUBLE_EQ(c.envelope.min_person_distance_m, d.envelope.min_person_distance_m);
  EXPECT_DOUBLE_EQ(c.envelope.slow_radius_m, d.envelope.slow_radius_m);
  EXPECT_DOUBLE_EQ(c.envelope.near_person_speed, d.envelope.near_person_speed);
  EXPECT_DOUBLE_EQ(c.envelope.approach_rate, d.envelope.approach_rate);
  EXPECT_DOUBLE_EQ(c.envelope.obstacle_stop_distance_m, d.envelope.obstacle_stop_distance_m);
  EXPECT_DOUBLE_EQ(c.envelope.obstacle_brake_decel, d.envelope.obstacle_brake_decel);
  EXPECT_DOUBLE_EQ(c.envelope.corridor_margin_m, d.envelope.corridor_margin_m);
  EXPECT_DOUBLE_EQ(c.envelope.person_exclusion_radius_m, d.envelope.person_exclusion_radius_m);
  EXPECT_DOUBLE_EQ(c.envelope.laser_half_fov_rad, d.envelope.laser_half_fov_rad);
  EXPECT_DOUBLE_EQ(c.envelope.unseen_speed, d.envelope.unseen_speed);
  EXPECT_EQ(c.envelope.memory.enabled, d.envelope.memory.enabled);
  EXPECT_DOUBLE_EQ(c.envelope.memory.radius_m, d.envelope.memory.radius_m);
  EXPECT_DOUBLE_EQ(c.envelope.memory.max_age_s, d.envelope.memory.max_age_s);
  EXPECT_EQ(c.envelope.people_memory.enabled, d.envelope.people_memory.enabled);
  EXPECT_DOUBLE_EQ(c.envelope.people_memory.walk_speed_mps, d.envelope.people_memory.walk_speed_mps);
  EXPECT_DOUBLE_EQ(c.envelope.people_memory.max_radius_m, d.envelope.people_memory.max_radius_m);
  EXPECT_DOUBLE_EQ(c.envelope.people_memory.max_age_s, d.envelope.people_memory.max_age_s);
  EXPECT_DOUBLE_EQ(c.envelope.people_memory.unseen_after_s, d.envelope.people_memory.unseen_after_s);

  EXPECT_DOUBLE_EQ(c.roam.speed, d.roam.speed);
  EXPECT_DOUBLE_EQ(c.roam.turn_gain, d.roam.turn_gain);
  EXPECT_DOUBLE_EQ(c.roam.max_turn_rate, d.roam.max_turn_rate);
  EXPECT_DOUBLE_EQ(c.roam.turn_in_place_error, d.roam.turn_in_place_error);
  EXPECT_DOUBLE_EQ(c.roam.clearance_m, d.roam.clearance_m);
  EXPECT_DOUBLE_EQ(c.roam.min_leg_s, d.roam.min_leg_s);
  EXPECT_DOUBLE_EQ(c.roam.max_leg_s, d.roam.max_leg_s);
  EXPECT_DOUBLE_EQ(c.roam.search_half_angle_rad, d.roam.search_half_angle_rad);
  EXPECT_EQ(c.roam.candidates, d.roam.candidates);
  EXPECT_DOUBLE_EQ(c.roam.escape_free_m, d.roam.escape_free_m);
  EXPECT_EQ(c.roam.seed, d.roam.seed);

  EXPECT_DOUBLE_EQ(c.field.gain, d.field.gain);
  EXPECT_DOUBLE_EQ(c.field.max_speed, d.field.max_speed);
  expect_same_set(c.field.psi0, d.field.psi0);
  expect_same_set(c.field.psi1, d.field.psi1);
}

TEST(ConfigGame, EverySectionIsRead) {
  const LoadResult r = load_config_text(R"(
[game]
learning_rate = 60
evaluation_period_s = 15
max_periods_per_game = 4
new_case_takes_current_psi = false
approach_timeout_s = 30
motion_view_rad = 0
pass_over_s = 15
[cbr]
position_radius_m = 0.3
heading_radius_deg = 45
[motion]
max_linear_speed = 0.5
[envelope]
min_person_distance_m = 0.5
laser_half_fov_rad = 1.5
[roam]
seed = 77
max_leg_s = 12
[field]
gain = 2.0
[field.psi1]
attractor = { weight = -1.2, mean_x_m = 1.8, mean_y_m = 0.1, sigma_along_m = 1.1, sigma_across_m = 1.3 }
)",
                                        "t");
  expect_no_errors(r, "t");
  const controller::ControllerParams& c = r.config.controller;
  EXPECT_EQ(c.game.learning_rate, 60);
  EXPECT_DOUBLE_EQ(c.game.evaluation_period_s, 15.0);
  EXPECT_EQ(c.game.max_periods_per_game, 4U);
  EXPECT_FALSE(c.game.new_case_takes_current_psi);
  EXPECT_DOUBLE_EQ(c.game.approach_timeout_s, 30.0);
  EXPECT_DOUBLE_EQ(c.game.motion_view_rad, 0.0);
  EXPECT_EQ(c.pass_over, core::from_seconds(15.0));
  EXPECT_DOUBLE_EQ(c.cbr.position_radius_m, 0.3);
  EXPECT_NEAR(c.cbr.heading_radius_rad, M_PI / 4.0, 1e-12);
  EXPECT_DOUBLE_EQ(c.limits.max_linear_speed, 0.5);
  EXPECT_DOUBLE_EQ(c.envelope.min_person_distance_m, 0.5);
  EXPECT_DOUBLE_EQ(c.envelope.laser_half_fov_rad, 1.5);
  EXPECT_EQ(c.roam.seed, 77U);
  EXPECT_DOUBLE_EQ(c.roam.max_leg_s, 12.0);
  EXPECT_DOUBLE_EQ(c.field.gain, 2.0);
  const field::Gaussian& a = c.field.psi1[3];
  EXPECT_DOUBLE_EQ(a.weight, -1.2);
  EXPECT_DOUBLE_EQ(a.mean.x, 1.8);
  EXPECT_DOUBLE_EQ(a.mean.y, 0.1);
  EXPECT_DOUBLE_EQ(a.sigma_along, 1.1);
  EXPECT_DOUBLE_EQ(a.sigma_across, 1.3);
  // Keys not given keep their defaults.
  expect_same_set(c.field.psi0, field::FieldParams{}.psi0);
  EXPECT_DOUBLE_EQ(c.game.avoid_duration_s, game::GameParams{}.avoid_duration_s);
}

TEST(ConfigGame, ThePeopleMemoryIsReadAndChecked) {
  const LoadResult ok = load_config_text(R"(
[envelope]
people_memory_enabled = false
people_memory_walk_speed = 1.5
people_memory_max_radius_m = 2.0
people_memory_max_age_s = 4.0
people_memory_unseen_after_s = 0.5
)",
                                         "t");
  EXPECT_TRUE(ok.errors.empty());
  const motion::PersonMemoryParams& m = ok.config.controller.envelope.people_memory;
  EXPECT_FALSE(m.enabled);
  EXPECT_DOUBLE_EQ(m.walk_speed_mps, 1.5);
  EXPECT_DOUBLE_EQ(m.max_radius_m, 2.0);
  EXPECT_DOUBLE_EQ(m.max_age_s, 4.0);
  EXPECT_DOUBLE_EQ(m.unseen_after_s, 0.5);
  const LoadResult bad = load_config_text(R"(
[envelope]
people_memory_walk_speed = 0
people_memory_max_age_s = 1.0
people_memory_unseen_after_s = 2.0
)",
                                          "t");
  EXPECT_TRUE(has_error(bad, "envelope.people_memory_walk_speed", "0 is out of range: allowed 0.1 to 3"));
  EXPECT_TRUE(has_error(bad, "envelope.people_memory_unseen_after_s", "less than people_memory_max_age_s"));
  EXPECT_EQ(bad.errors.size(), 2U);
  const motion::PersonMemoryParams d;
  EXPECT_DOUBLE_EQ(bad.config.controller.envelope.people_memory.unseen_after_s, d.unseen_after_s);
  EXPECT_DOUBLE_EQ(bad.config.controller.envelope.people_memory.max_age_s, d.max_age_s);
}

TEST(ConfigGame, BadValuesAreNamedAndFallBackToDefaults) {
  const LoadResult r = load_config_text(R"(
[game]
learning_rate = 140
initial_psi = "half"
approach_distance_m = 0.4
approach_timeout_s = -1
motion_view_rad = 3.5
pass_over_s = 4000
[cbr]
heading_radius_deg = 0
[envelope]
robot_radius_m = 0.5
min_person_distance_m = 0.4
[roam]
min_leg_s = 8
max_leg_s = 4
clearance_m = 0.5
escape_free_m = 0.6
[field.psi0]
attractor = { weight = 1.0 }
body = { weight = -0.5, colour = "red" }
[field.psi1]
elbow = { weight = 1.0 }
)",
                                        "t");
  EXPECT_TRUE(has_error(r, "game.learning_rate", "140 is out of range: allowed 0 to 100"));
  EXPECT_TRUE(has_error(r, "game.initial_psi", "expected a number, got a string"));
  EXPECT_TRUE(has_error(r, "game.approach_distance_m", "at least envelope.min_person_distance_m"));
  EXPECT_TRUE(has_error(r, "game.approach_timeout_s", "-1 is out of range: allowed 0 to 3600"));
  EXPECT_TRUE(has_error(r, "game.motion_view_rad", "out of range"));
  EXPECT_TRUE(has_error(r, "game.pass_over_s", "4000 is out of range: allowed 0 to 3600"));
  EXPECT_TRUE(has_error(r, "cbr.heading_radius_deg", "out of range: allowed 1 to 180"));
  EXPECT_TRUE(has_error(r, "envelope.min_person_distance_m", "larger than robot_radius_m"));
  EXPECT_TRUE(has_error(r, "roam.max_leg_s", "at least min_leg_s"));
  EXPECT_TRUE(has_error(r, "roam.escape_free_m", "must not exceed clearance_m"));
  EXPECT_TRUE(has_error(r, "field.psi0.attractor.weight", "must be negative"));
  EXPECT_TRUE(has_error(r, "field.psi0.body.weight", "only the attractor is negated"));
  EXPECT_TRUE(has_error(r, "field.psi0.body.colour", "unknown key"));
  EXPECT_TRUE(has_error(r, "field.psi1.elbow", "unknown key"));
  EXPECT_EQ(r.errors.size(), 14U);
  const controller::ControllerParams d;
  const controller::ControllerParams& c = r.config.controller;
  EXPECT_EQ(c.game.learning_rate, d.game.learning_rate);
  EXPECT_FLOAT_EQ(c.game.initial_psi, d.game.initial_psi);
  EXPECT_DOUBLE_EQ(c.game.approach_timeout_s, d.game.approach_timeout_s);
  EXPECT_DOUBLE_EQ(c.game.motion_view_rad, d.game.motion_view_rad);
  EXPECT_EQ(c.pass_over, d.pass_over);
  EXPECT_DOUBLE_EQ(c.cbr.heading_radius_rad, d.cbr.heading_radius_rad);
  EXPECT_DOUBLE_EQ(c.envelope.robot_radius_m, d.envelope.robot_radius_m);
  EXPECT_DOUBLE_EQ(c.envelope.min_person_distance_m, d.envelope.min_person_distance_m);
  EXPECT_LE(c.roam.min_leg_s, c.roam.max_leg_s);
  EXPECT_LE(c.roam.escape_free_m, c.roam.clearance_m);
  EXPECT_LT(c.field.psi0[3].weight, 0.0);
  EXPECT_GE(c.field.psi0[0].weight, 0.0);
  EXPECT_GE(c.game.approach_distance_m, c.envelope.min_person_distance_m);
}

TEST(ConfigGame, TheControllersKinematicsFollowTheRobotSection) {
  const LoadResult r3 = load_config_text("", "t");
  const motion::OmniModel robotino3 = motion::robotino3();
  EXPECT_DOUBLE_EQ(r3.config.controller.model.base_radius_m, robotino3.base_radius_m);
  EXPECT_DOUBLE_EQ(r3.config.controller.model.gear_ratio, robotino3.gear_ratio);
  const LoadResult r2 = load_config_text("[robot]\nmodel = \"robotino2\"\nmax_motor_rpm = 2500\n", "t");
  ASSERT_TRUE(r2.ok());
  const motion::OmniModel robotino2 = motion::robotino2();
  EXPECT_DOUBLE_EQ(r2.config.controller.model.base_radius_m, robotino2.base_radius_m);
  EXPECT_DOUBLE_EQ(r2.config.controller.model.wheel_radius_m, robotino2.wheel_radius_m);
  EXPECT_DOUBLE_EQ(r2.config.controller.model.gear_ratio, robotino2.gear_ratio);
  EXPECT_DOUBLE_EQ(r2.config.controller.model.encoder_ticks_per_rev, robotino2.encoder_ticks_per_rev);
  EXPECT_DOUBLE_EQ(r2.config.controller.model.max_motor_rpm, 2500.0);
}

}  // namespace
}  // namespace robogame::config

namespace robogame::config {
namespace {

using test::expect_no_errors;
using test::has_error;

TEST(ConfigGame, TheStuckEvaluateEscapeIsReadAndChecked) {
  const LoadResult ok = load_config_text(R"(
[game]
stuck_escape_s = 6
escape_duration_s = 1.5
escape_speed = 0.2
max_escapes_per_game = 2
)",
                                         "t");
  expect_no_errors(ok, "t");
  const game::GameParams& g = ok.config.controller.game;
  EXPECT_DOUBLE_EQ(g.stuck_escape_s, 6.0);
  EXPECT_DOUBLE_EQ(g.escape_duration_s, 1.5);
  EXPECT_DOUBLE_EQ(g.escape_speed, 0.2);
  EXPECT_EQ(g.max_escapes_per_game, 2U);
  const LoadResult bad = load_config_text(R"(
[game]
stuck_escape_s = -1
escape_duration_s = 0
escape_speed = 3
max_escapes_per_game = -2
)",
                                          "t");
  EXPECT_TRUE(has_error(bad, "game.stuck_escape_s", "-1 is out of range: allowed 0 to 600"));
  EXPECT_TRUE(has_error(bad, "game.escape_duration_s", "out of range: allowed 0.1 to 30"));
  EXPECT_TRUE(has_error(bad, "game.escape_speed", "3 is out of range: allowed 0.05 to 1"));
  EXPECT_TRUE(has_error(bad, "game.max_escapes_per_game", "-2 is out of range: allowed 0 to 1000"));
  EXPECT_EQ(bad.errors.size(), 4U);
  const game::GameParams d;
  EXPECT_DOUBLE_EQ(bad.config.controller.game.stuck_escape_s, d.stuck_escape_s);
  EXPECT_EQ(bad.config.controller.game.max_escapes_per_game, d.max_escapes_per_game);
}

}  // namespace
}  // namespace robogame::config
