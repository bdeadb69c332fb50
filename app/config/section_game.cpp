#include <algorithm>
#include <array>
#include <limits>
#include <numbers>
#include <string>

#include "app/config/config.hpp"

namespace robogame::config {
namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

// The four terms of a parameter set by name, in the order of field::FieldParams.
constexpr std::array<const char*, field::kGaussians> kTermNames = {"body", "reach", "behind", "attractor"};
constexpr std::size_t kAttractor = 3;

void load_gaussian_set(ConfigSection& field_table, const char* name, const field::GaussianSet& defaults,
                       field::GaussianSet& set) {
  ConfigSection s = field_table.section(name);
  for (std::size_t k = 0; k < field::kGaussians; ++k) {
    ConfigSection t = s.section(kTermNames[k]);
    field::Gaussian& g = set[k];
    g.weight = t.number("weight", g.weight, -10.0, 10.0);
    g.mean.x = t.number("mean_x_m", g.mean.x, -5.0, 5.0);
    g.mean.y = t.number("mean_y_m", g.mean.y, -5.0, 5.0);
    g.sigma_along = t.number("sigma_along_m", g.sigma_along, 0.01, 5.0);
    g.sigma_across = t.number("sigma_across_m", g.sigma_across, 0.01, 5.0);
    // One term attracts (negated), the others repel: a sign the other way round turns the game inside out.
    const bool attractor = k == kAttractor;
    if (attractor && !(g.weight < 0.0)) {
      t.error("weight", "must be negative: the attractor is the negated term that pulls the robot");
      g.weight = defaults[k].weight;
    } else if (!attractor && g.weight < 0.0) {
      t.error("weight", "must be 0 or more: only the attractor is negated");
      g.weight = defaults[k].weight;
    }
  }
}

}  // namespace

void load_game_section(ConfigReader& reader, game::GameParams& out) {
  ConfigSection s = reader.section("game");
  out.avoid_duration_s = s.number("avoid_duration_s", out.avoid_duration_s, 0.5, 30.0);
  out.avoid_speed = s.number("avoid_speed", out.avoid_speed, 0.0, 2.0);
  out.evaluation_period_s = s.number("evaluation_period_s", out.evaluation_period_s, 1.0, 600.0);
  out.initial_psi =
      static_cast<float>(s.number("initial_psi", static_cast<double>(out.initial_psi), 0.0, 1.0));
  out.learning_rate = static_cast<int>(s.integer("learning_rate", out.learning_rate, 0, 100));
  out.new_case_takes_current_psi = s.boolean("new_case_takes_current_psi", out.new_case_takes_current_psi);
  out.player_lost_timeout_s = s.number("player_lost_timeout_s", out.player_lost_timeout_s, 0.5, 120.0);
  out.person_confirm_s = s.number("person_confirm_s", out.person_confirm_s, 0.0, 10.0);
  out.max_start_range_m = s.number("max_start_range_m", out.max_start_range_m, 0.5, 10.0);
  out.cup_settle_s = s.number("cup_settle_s", out.cup_settle_s, 0.0, 2.0);
  out.approach_distance_m = s.number("approach_distance_m", out.approach_distance_m, 0.3, 3.0);
  out.approach_speed = s.number("approach_speed", out.approach_speed, 0.0, 2.0);
  out.approach_gain = s.number("approach_gain", out.approach_gain, 0.05, 20.0);
  out.detour_radius_m = s.number("detour_radius_m", out.detour_radius_m, 0.2, 5.0);
  out.rest_after_game_s = s.number("rest_after_game_s", out.rest_after_game_s, 0.0, 3600.0);
  out.approach_timeout_s = s.number("approach_timeout_s", out.approach_timeout_s, 0.0, 3600.0);
  out.face_gain = s.number("face_gain", out.face_gain, 0.0, 20.0);
  out.max_face_rate = s.number("max_face_rate", out.max_face_rate, 0.0, 6.0);
  out.motion_view_rad = s.number("motion_view_rad", out.motion_view_rad, 0.0, std::numbers::pi);
  out.stuck_escape_s = s.number("stuck_escape_s", out.stuck_escape_s, 0.0, 600.0);
  out.escape_duration_s = s.number("escape_duration_s", out.escape_duration_s, 0.1, 30.0);
  out.escape_speed = s.number("escape_speed", out.escape_speed, 0.05, 1.0);
  out.max_escapes_per_game =
      static_cast<std::uint32_t>(s.integer("max_escapes_per_game", out.max_escapes_per_game, 0, 1000));
  out.max_periods_per_game =
      static_cast<std::uint32_t>(s.integer("max_periods_per_game", out.max_periods_per_game, 0, 1000));
  const std::string rule =
      s.choice("psi_rule", game::to_string(out.psi_rule), {"paper", "success_band", "adaptive_rate"});
  out.psi_rule = rule == "success_band"    ? game::PsiRule::kSuccessBand
                 : rule == "adaptive_rate" ? game::PsiRule::kAdaptiveRate
                                           : game::PsiRule::kPaper;
  const game::GameParams defaults;
  // The PSI rules' parameters are floats in GameParams: read as numbers in [min, max].
  auto read_float = [&s](const char* key, float& value, double min, double max) {
    value = static_cast<float>(s.number(key, static_cast<double>(value), min, max));
  };
  read_float("success_band_low", out.success_band_low, 0.0, 1.0);
  read_float("success_band_high", out.success_band_high, 0.0, 1.0);
  read_float("success_band_step", out.success_band_step, 0.001, 1.0);
  read_float("success_band_step_max", out.success_band_step_max, 0.001, 1.0);
  read_float("success_band_grow", out.success_band_grow, 1.0, 4.0);
  read_float("success_band_shrink", out.success_band_shrink, 0.1, 1.0);
  read_float("adaptive_rate_min", out.adaptive_rate_min, 1.0, 100.0);
  read_float("adaptive_rate_max", out.adaptive_rate_max, 1.0, 100.0);
  read_float("adaptive_grow", out.adaptive_grow, 1.0, 4.0);
  read_float("adaptive_shrink", out.adaptive_shrink, 0.1, 1.0);
  read_float("adaptive_tolerance", out.adaptive_tolerance, 0.01, 1.0);
  read_float("recent_average_weight", out.recent_average_weight, 0.01, 1.0);
  // A range whose top lies below its bottom is an error; both ends then keep their defaults.
  auto check_range = [&s](const char* top_key, float& bottom, float& top, float default_bottom,
                          float default_top, const char* why) {
    if (top < bottom) {
      s.error(top_key, why);
      bottom = default_bottom;
      top = default_top;
    }
  };
  check_range("success_band_step_max", out.success_band_step, out.success_band_step_max,
              defaults.success_band_step, defaults.success_band_step_max,
              "must be at least success_band_step (the step grows from success_band_step up to it)");
  check_range("adaptive_rate_max", out.adaptive_rate_min, out.adaptive_rate_max, defaults.adaptive_rate_min,
              defaults.adaptive_rate_max,
              "must be at least adaptive_rate_min (the learning rate grows from adaptive_rate_min up to it)");
  if (!(out.success_band_low < out.success_band_high)) {
    s.error("success_band_high", "must be larger than success_band_low (the band of wanted success rates)");
    out.success_band_low = defaults.success_band_low;
    out.success_band_high = defaults.success_band_high;
  }
}

void load_cbr_section(ConfigReader& reader, cbr::CbrParams& out) {
  ConfigSection s = reader.section("cbr");
  out.position_radius_m = s.number("position_radius_m", out.position_radius_m, 0.05, 5.0);
  // In degrees in the file; converted only when given, so that the default stays exactly pi / 6.
  if (s.has("heading_radius_deg")) {
    out.heading_radius_rad =
        s.number("heading_radius_deg", out.heading_radius_rad / kRadPerDeg, 1.0, 180.0) * kRadPerDeg;
  }
  out.eviction_sample =
      static_cast<std::uint32_t>(s.integer("eviction_sample", out.eviction_sample, 1, 4096));
}

void load_motion_section(ConfigReader& reader, motion::MotionLimits& out) {
  ConfigSection s = reader.section("motion");
  out.max_linear_speed = s.number("max_linear_speed", out.max_linear_speed, 0.05, 2.0);
  out.max_angular_speed = s.number("max_angular_speed", out.max_angular_speed, 0.1, 6.0);
  out.max_linear_accel = s.number("max_linear_accel", out.max_linear_accel, 0.1, 10.0);
  out.max_angular_accel = s.number("max_angular_accel", out.max_angular_accel, 0.1, 30.0);
}

void load_envelope_section(ConfigReader& reader, motion::EnvelopeParams& out) {
  ConfigSection s = reader.section("envelope");
  out.robot_radius_m = s.number("robot_radius_m", out.robot_radius_m, 0.1, 1.0);
  out.min_person_distance_m = s.number("min_person_distance_m", out.min_person_distance_m, 0.2, 3.0);
  out.slow_radius_m = s.number("slow_radius_m", out.slow_radius_m, 0.2, 10.0);
  out.near_person_speed = s.number("near_person_speed", out.near_person_speed, 0.0, 2.0);
  out.approach_rate = s.number("approach_rate", out.approach_rate, 0.1, 20.0);
  out.obstacle_stop_distance_m = s.number("obstacle_stop_distance_m", out.obstacle_stop_distance_m, 0.0, 1.0);
  out.obstacle_brake_decel = s.number("obstacle_brake_decel", out.obstacle_brake_decel, 0.1, 5.0);
  out.corridor_margin_m = s.number("corridor_margin_m", out.corridor_margin_m, 0.0, 0.5);
  out.person_exclusion_radius_m =
      s.number("person_exclusion_radius_m", out.person_exclusion_radius_m, 0.0, 1.0);
  out.laser_half_fov_rad = s.number("laser_half_fov_rad", out.laser_half_fov_rad, 0.2, std::numbers::pi);
  out.unseen_speed = s.number("unseen_speed", out.unseen_speed, 0.0, 2.0);
  out.memory.enabled = s.boolean("memory_enabled", out.memory.enabled);
  out.memory.radius_m = s.number("memory_radius_m", out.memory.radius_m, 0.3, 5.0);
  out.memory.max_age_s = s.number("memory_max_age_s", out.memory.max_age_s, 0.5, 600.0);
  motion::PersonMemoryParams& people = out.people_memory;
  people.enabled = s.boolean("people_memory_enabled", people.enabled);
  people.walk_speed_mps = s.number("people_memory_walk_speed", people.walk_speed_mps, 0.1, 3.0);
  people.max_radius_m = s.number("people_memory_max_radius_m", people.max_radius_m, 0.0, 5.0);
  people.max_age_s = s.number("people_memory_max_age_s", people.max_age_s, 0.1, 30.0);
  people.unseen_after_s = s.number("people_memory_unseen_after_s", people.unseen_after_s, 0.0, 5.0);
  if (people.unseen_after_s >= people.max_age_s) {
    s.error(
        "people_memory_unseen_after_s",
        "must be less than people_memory_max_age_s (a person would be forgotten before counting as unseen)");
    people.unseen_after_s = motion::PersonMemoryParams{}.unseen_after_s;
    people.max_age_s = motion::PersonMemoryParams{}.max_age_s;
  }
  if (out.min_person_distance_m <= out.robot_radius_m) {
    s.error("min_person_distance_m",
            "must be larger than robot_radius_m (it is measured from the robot's centre to the person's)");
    out.min_person_distance_m = motion::EnvelopeParams{}.min_person_distance_m;
    out.robot_radius_m = motion::EnvelopeParams{}.robot_radius_m;
  }
  if (out.slow_radius_m < out.min_person_distance_m) {
    s.error("slow_radius_m", "must be at least min_person_distance_m (the slow zone surrounds it)");
    out.slow_radius_m = std::max(out.min_person_distance_m, motion::EnvelopeParams{}.slow_radius_m);
  }
}

void load_roam_section(ConfigReader& reader, motion::RoamParams& out) {
  ConfigSection s = reader.section("roam");
  out.speed = s.number("speed", out.speed, 0.0, 2.0);
  out.turn_gain = s.number("turn_gain", out.turn_gain, 0.1, 20.0);
  out.max_turn_rate = s.number("max_turn_rate", out.max_turn_rate, 0.1, 6.0);
  out.turn_in_place_error =
      s.number("turn_in_place_error_rad", out.turn_in_place_error, 0.0, std::numbers::pi);
  out.clearance_m = s.number("clearance_m", out.clearance_m, 0.1, 5.0);
  out.min_leg_s = s.number("min_leg_s", out.min_leg_s, 0.1, 600.0);
  out.max_leg_s = s.number("max_leg_s", out.max_leg_s, 0.1, 600.0);
  if (out.max_leg_s < out.min_leg_s) {
    s.error("max_leg_s", "must be at least min_leg_s");
    out.min_leg_s = motion::RoamParams{}.min_leg_s;
    out.max_leg_s = motion::RoamParams{}.max_leg_s;
  }
  out.search_half_angle_rad =
      s.number("search_half_angle_rad", out.search_half_angle_rad, 0.0, std::numbers::pi);
  out.candidates = static_cast<std::uint32_t>(s.integer("candidates", out.candidates, 1, 181));
  out.escape_free_m = s.number("escape_free_m", out.escape_free_m, 0.0, 5.0);
  if (out.escape_free_m > out.clearance_m) {
    s.error("escape_free_m", "must not exceed clearance_m");
    out.escape_free_m = std::min(motion::RoamParams{}.escape_free_m, out.clearance_m);
  }
  out.seed = static_cast<std::uint64_t>(
      s.integer("seed", static_cast<std::int64_t>(out.seed), 0, std::numeric_limits<std::int64_t>::max()));
}

void load_field_section(ConfigReader& reader, field::FieldParams& out) {
  ConfigSection s = reader.section("field");
  out.gain = s.number("gain", out.gain, 0.01, 100.0);
  out.max_speed = s.number("max_speed", out.max_speed, 0.01, 2.0);
  const field::FieldParams defaults;
  load_gaussian_set(s, "psi0", defaults.psi0, out.psi0);
  load_gaussian_set(s, "psi1", defaults.psi1, out.psi1);
}

void load_game_core_sections(ConfigReader& reader, controller::ControllerParams& out) {
  load_game_section(reader, out.game);
  // The controller's, but it belongs with the game's timing: how long a person not to be played with now
  // is left alone.
  ConfigSection game_table = reader.section("game");
  out.pass_over = game_table.seconds("pass_over_s", out.pass_over, 0.0, 3600.0);
  load_cbr_section(reader, out.cbr);
  load_motion_section(reader, out.limits);
  load_envelope_section(reader, out.envelope);
  load_roam_section(reader, out.roam);
  load_field_section(reader, out.field);
  // The robot waits in front of the person, never inside the envelope's minimum distance.
  if (out.game.approach_distance_m < out.envelope.min_person_distance_m) {
    game_table.error("approach_distance_m", "must be at least envelope.min_person_distance_m");
    out.game.approach_distance_m =
        std::max(game::GameParams{}.approach_distance_m, out.envelope.min_person_distance_m);
  }
}

}  // namespace robogame::config
