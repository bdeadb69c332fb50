#include "app/config/config.hpp"
#include "firmware/core/angles.hpp"

namespace robogame::config {
namespace {

// Reads a count of scans or returns into an int field.
int count(ConfigSection& s, std::string_view key, int fallback, std::int64_t min, std::int64_t max) {
  return static_cast<int>(s.integer(key, fallback, min, max));
}

void load_segmentation(ConfigSection s, perception::SegmentationParams& out) {
  out.jump_base = s.number("jump_base", out.jump_base, 0.01, 1.0);
  out.jump_per_metre = s.number("jump_per_metre", out.jump_per_metre, 0.0, 0.5);
  out.max_gap_beams = count(s, "max_gap_beams", out.max_gap_beams, 0, 10);
  out.max_range = s.number("max_range", out.max_range, 0.5, 60.0);
  out.lone_return_max_run = s.number("lone_return_max_run", out.lone_return_max_run, 0.0, 2.0);
}

void load_legs(ConfigSection s, perception::LegParams& out) {
  out.min_points = count(s, "min_points", out.min_points, 2, 100);
  out.min_width = s.number("min_width", out.min_width, 0.0, 1.0);
  out.max_width = s.number("max_width", out.max_width, 0.01, 1.0);
  out.max_occluded_width = s.number("max_occluded_width", out.max_occluded_width, 0.01, 1.0);
  out.merged_min_width = s.number("merged_min_width", out.merged_min_width, 0.01, 2.0);
  out.merged_max_width = s.number("merged_max_width", out.merged_max_width, 0.01, 2.0);
  out.iav_min_points = count(s, "iav_min_points", out.iav_min_points, 3, 1000);
  out.iav_drop_ends_above = count(s, "iav_drop_ends_above", out.iav_drop_ends_above, 3, 1000);
  out.iav_mean_min = s.number("iav_mean_min", out.iav_mean_min, 0.0, core::kPi);
  out.iav_mean_max = s.number("iav_mean_max", out.iav_mean_max, 0.0, core::kPi);
  out.iav_std_max = s.number("iav_std_max", out.iav_std_max, 0.0, core::kPi);
  out.line_mean_tol = s.number("line_mean_tol", out.line_mean_tol, 0.0, core::kPi);
  out.line_std_max = s.number("line_std_max", out.line_std_max, 0.0, core::kPi);
  out.leg_radius = s.number("leg_radius", out.leg_radius, 0.0, 0.3);
  out.min_probability = s.number("min_probability", out.min_probability, 0.001, 0.999);
  out.rule_probability = s.number("rule_probability", out.rule_probability, 0.001, 0.999);
  if (out.min_width > out.max_width) {
    s.error("min_width", "must not be above max_width");
  }
  if (out.merged_min_width >= out.merged_max_width) {
    s.error("merged_min_width", "must be below merged_max_width");
  }
  if (out.iav_mean_min >= out.iav_mean_max) {
    s.error("iav_mean_min", "must be below iav_mean_max");
  }
}

void load_kalman(ConfigSection s, perception::KalmanParams& out) {
  out.sigma_acceleration = s.number("sigma_acceleration", out.sigma_acceleration, 0.01, 50.0);
  out.sigma_measurement_pair = s.number("sigma_measurement_pair", out.sigma_measurement_pair, 0.001, 2.0);
  out.sigma_measurement_single =
      s.number("sigma_measurement_single", out.sigma_measurement_single, 0.001, 2.0);
  out.initial_speed_sigma = s.number("initial_speed_sigma", out.initial_speed_sigma, 0.01, 10.0);
  out.velocity_damping_per_miss =
      s.number("velocity_damping_per_miss", out.velocity_damping_per_miss, 0.0, 1.0);
  out.turn_rate_smoothing = s.number("turn_rate_smoothing", out.turn_rate_smoothing, 0.0, 1.0);
  out.max_turn_rate = s.number("max_turn_rate", out.max_turn_rate, 0.0, 20.0);
  out.turn_rate_min_speed = s.number("turn_rate_min_speed", out.turn_rate_min_speed, 0.0, 5.0);
}

void load_gait(ConfigSection s, perception::GaitModelParams& out) {
  out.enabled = s.boolean("enabled", out.enabled);
  out.step_length = s.number("step_length", out.step_length, 0.1, 2.0);
  out.half_width = s.number("half_width", out.half_width, 0.0, 0.5);
  out.max_half_width = s.number("max_half_width", out.max_half_width, 0.0, 1.0);
  out.identity_margin = s.number("identity_margin", out.identity_margin, 0.0, 2.0);
  out.initial_swing_sigma = s.number("initial_swing_sigma", out.initial_swing_sigma, 0.001, 1.0);
  out.sigma_swing = s.number("sigma_swing", out.sigma_swing, 0.001, 1.0);
  out.sigma_swing_acceleration =
      s.number("sigma_swing_acceleration", out.sigma_swing_acceleration, 0.0, 100.0);
  out.width_smoothing = s.number("width_smoothing", out.width_smoothing, 0.0, 1.0);
  out.min_pairs = count(s, "min_pairs", out.min_pairs, 1, 1000);
  out.min_speed = s.number("min_speed", out.min_speed, 0.0, 5.0);
  out.max_heading_change = s.number("max_heading_change", out.max_heading_change, 0.0, 3.15);
  out.sigma_measurement_single =
      s.number("sigma_measurement_single", out.sigma_measurement_single, 0.001, 2.0);
}

void load_tracker(ConfigSection s, perception::TrackerParams& out) {
  out.gate_base = s.number("gate_base", out.gate_base, 0.01, 5.0);
  out.gate_max = s.number("gate_max", out.gate_max, 0.01, 5.0);
  out.gate_missing_cost = s.number("gate_missing_cost", out.gate_missing_cost, 0.0, 5.0);
  out.pair_max_distance = s.number("pair_max_distance", out.pair_max_distance, 0.05, 3.0);
  out.birth_pair_max_distance = s.number("birth_pair_max_distance", out.birth_pair_max_distance, 0.05, 3.0);
  out.birth_from_single_leg = s.boolean("birth_from_single_leg", out.birth_from_single_leg);
  out.birth_from_leg_hidden_by_its_pair =
      s.boolean("birth_from_leg_hidden_by_its_pair", out.birth_from_leg_hidden_by_its_pair);
  out.hidden_leg_min_width = s.number("hidden_leg_min_width", out.hidden_leg_min_width, 0.0, 1.0);
  out.min_track_separation = s.number("min_track_separation", out.min_track_separation, 0.0, 5.0);
  out.merge_distance = s.number("merge_distance", out.merge_distance, 0.0, 5.0);
  out.merge_max_velocity_difference =
      s.number("merge_max_velocity_difference", out.merge_max_velocity_difference, 0.0, 100.0);
  out.confirm_hits = count(s, "confirm_hits", out.confirm_hits, 1, 1000);
  out.confirm_min_travel = s.number("confirm_min_travel", out.confirm_min_travel, 0.0, 20.0);
  out.confirm_min_straightness = s.number("confirm_min_straightness", out.confirm_min_straightness, 0.0, 1.0);
  out.confirm_min_speed = s.number("confirm_min_speed", out.confirm_min_speed, 0.0, 5.0);
  out.confirm_max_age = count(s, "confirm_max_age", out.confirm_max_age, 1, 100000);
  out.confirm_min_travel_with_pairs =
      s.number("confirm_min_travel_with_pairs", out.confirm_min_travel_with_pairs, 0.0, 20.0);
  out.confirm_min_pair_share = s.number("confirm_min_pair_share", out.confirm_min_pair_share, 0.0, 1.0);
  out.confirm_window = count(s, "confirm_window", out.confirm_window, 2,
                             static_cast<std::int64_t>(perception::kMaxConfirmWindow));
  out.confirm_by_travel = s.boolean("confirm_by_travel", out.confirm_by_travel);
  out.confirm_by_evidence = s.boolean("confirm_by_evidence", out.confirm_by_evidence);
  out.evidence_max_range = s.number("evidence_max_range", out.evidence_max_range, 0.1, 60.0);
  out.evidence_min_pairs = count(s, "evidence_min_pairs", out.evidence_min_pairs, 0, 1000);
  out.evidence_far_range = s.number("evidence_far_range", out.evidence_far_range, 0.1, 60.0);
  out.evidence_far_min_pairs = count(s, "evidence_far_min_pairs", out.evidence_far_min_pairs, 0, 1000);
  out.evidence_far_min_hits = count(s, "evidence_far_min_hits", out.evidence_far_min_hits, 0, 1000);
  out.leg_evidence_cap = s.number("leg_evidence_cap", out.leg_evidence_cap, 0.0, 20.0);
  out.pair_evidence = s.number("pair_evidence", out.pair_evidence, 0.0, 20.0);
  out.scan_evidence_offset = s.number("scan_evidence_offset", out.scan_evidence_offset, -20.0, 20.0);
  out.static_leg_evidence = s.number("static_leg_evidence", out.static_leg_evidence, 0.0, 20.0);
  out.miss_evidence = s.number("miss_evidence", out.miss_evidence, 0.0, 20.0);
  out.rigid_pair_evidence = s.number("rigid_pair_evidence", out.rigid_pair_evidence, 0.0, 20.0);
  out.rigid_pair_max_change = s.number("rigid_pair_max_change", out.rigid_pair_max_change, 0.0, 0.2);
  out.rigid_pair_min_speed = s.number("rigid_pair_min_speed", out.rigid_pair_min_speed, 0.0, 5.0);
  out.confirm_confidence = s.number("confirm_confidence", out.confirm_confidence, 0.0, 100.0);
  out.drop_confidence = s.number("drop_confidence", out.drop_confidence, -100.0, 100.0);
  out.max_confidence = s.number("max_confidence", out.max_confidence, 0.0, 100.0);
  out.birth_single_min_probability =
      s.number("birth_single_min_probability", out.birth_single_min_probability, 0.01, 0.99);
  out.tentative_miss_limit = count(s, "tentative_miss_limit", out.tentative_miss_limit, 0, 1000);
  out.tentative_far_miss_limit = count(s, "tentative_far_miss_limit", out.tentative_far_miss_limit, 0, 1000);
  out.confirmed_miss_limit = count(s, "confirmed_miss_limit", out.confirmed_miss_limit, 0, 1000);
  out.max_position_sigma = s.number("max_position_sigma", out.max_position_sigma, 0.01, 10.0);
  out.heading_min_speed = s.number("heading_min_speed", out.heading_min_speed, 0.0, 5.0);
  out.max_scan_interval = s.number("max_scan_interval", out.max_scan_interval, 0.01, 60.0);
  out.memory_time = s.number("memory_time", out.memory_time, 0.0, 60.0);
  out.memory_gate_base = s.number("memory_gate_base", out.memory_gate_base, 0.0, 5.0);
  out.memory_gate_per_second = s.number("memory_gate_per_second", out.memory_gate_per_second, 0.0, 5.0);
  out.memory_gate_max = s.number("memory_gate_max", out.memory_gate_max, 0.0, 5.0);
  out.memory_min_hits = count(s, "memory_min_hits", out.memory_min_hits, 1, 1000);
  out.remember_min_hits = count(s, "remember_min_hits", out.remember_min_hits, 0, 100000);
  if (out.gate_base > out.gate_max) {
    s.error("gate_base", "must not be above gate_max");
  }
  if (out.memory_gate_base > out.memory_gate_max) {
    s.error("memory_gate_base", "must not be above memory_gate_max");
  }
  if (out.drop_confidence >= out.confirm_confidence) {
    s.error("drop_confidence",
            "must be below confirm_confidence (a track would be dropped before confirmed)");
  }
  if (out.max_confidence < out.confirm_confidence) {
    s.error("max_confidence",
            "must not be below confirm_confidence (no track could be confirmed by evidence)");
  }
  if (out.confirm_max_age < out.confirm_hits) {
    s.error("confirm_max_age", "must not be below confirm_hits (no track could ever be confirmed)");
  }
  load_kalman(s.section("kalman"), out.kalman);
  load_gait(s.section("gait"), out.gait);
}

void load_static_map(ConfigSection s, perception::StaticMapParams& out) {
  out.enabled = s.boolean("enabled", out.enabled);
  // The grid has a fixed number of cells: smaller cells cover less than the laser's reach and alias.
  out.cell_size = s.number("cell_size", out.cell_size, 0.05, 0.5);
  out.static_score = count(s, "static_score", out.static_score, 1, 255);
  out.max_score = count(s, "max_score", out.max_score, 1, 255);  // a cell's score is one byte
  out.max_static_fraction = s.number("max_static_fraction", out.max_static_fraction, 0.0, 1.0);
  out.standing_static_max_speed =
      s.number("standing_static_max_speed", out.standing_static_max_speed, 0.0, 1000.0);
  if (s.has("player_static_max_speed")) {
    (void)s.number("player_static_max_speed", 0.0, -1e300, 1e300);  // read: not reported as unknown too
    s.error("player_static_max_speed",
            "renamed standing_static_max_speed: it holds for every confirmed person, not only the player");
  }
  if (out.max_score < out.static_score) {
    s.error("max_score", "must not be below static_score (no cell could ever become static)");
  }
}

void load_player(ConfigSection s, perception::PlayerParams& out) {
  out.acquire_range = s.number("acquire_range", out.acquire_range, 0.1, 20.0);
  out.reacquire_radius = s.number("reacquire_radius", out.reacquire_radius, 0.0, 10.0);
  out.reacquire_time = s.number("reacquire_time", out.reacquire_time, 0.0, 600.0);
  out.player_miss_limit = count(s, "player_miss_limit", out.player_miss_limit, 0, 10000);
}

void load_ego_motion(ConfigSection s, perception::ScanMatcherParams& out) {
  out.beam_stride = count(s, "beam_stride", out.beam_stride, 1, 16);
  out.max_range = s.number("max_range", out.max_range, 0.5, 60.0);
  out.iterations = count(s, "iterations", out.iterations, 1, 100);
  out.search_beams = count(s, "search_beams", out.search_beams, 0, 20);
  out.initial_gate = s.number("initial_gate", out.initial_gate, 0.01, 5.0);
  out.final_gate = s.number("final_gate", out.final_gate, 0.01, 5.0);
  out.shrink_iterations = count(s, "shrink_iterations", out.shrink_iterations, 1, 100);
  out.huber_delta = s.number("huber_delta", out.huber_delta, 0.001, 1.0);
  out.range_noise_from = s.number("range_noise_from", out.range_noise_from, 0.1, 1000.0);
  out.exclusion_radius = s.number("exclusion_radius", out.exclusion_radius, 0.0, 2.0);
  out.normal_neighbours = count(s, "normal_neighbours", out.normal_neighbours, 1, 16);
  out.normal_max_jump = s.number("normal_max_jump", out.normal_max_jump, 0.005, 1.0);
  out.normal_radius = s.number("normal_radius", out.normal_radius, 0.01, 2.0);
  out.normal_max_spread = s.number("normal_max_spread", out.normal_max_spread, 0.0, 1.0);
  out.normal_max_flatness = s.number("normal_max_flatness", out.normal_max_flatness, 0.0, 1.0);
  out.min_inliers = count(s, "min_inliers", out.min_inliers, 3, 1088);
  out.min_inlier_share = s.number("min_inlier_share", out.min_inlier_share, 0.0, 1.0);
  out.max_rms_residual = s.number("max_rms_residual", out.max_rms_residual, 0.001, 1.0);
  out.min_constraint = s.number("min_constraint", out.min_constraint, 0.0, 1.0);
  out.prior_sigma_translation = s.number("prior_sigma_translation", out.prior_sigma_translation, 0.001, 10.0);
  out.prior_sigma_rotation = s.number("prior_sigma_rotation", out.prior_sigma_rotation, 0.001, 10.0);
  out.prediction_decay = s.number("prediction_decay", out.prediction_decay, 0.0, 1.0);
  out.max_speed = s.number("max_speed", out.max_speed, 0.01, 20.0);
  out.max_turn_rate = s.number("max_turn_rate", out.max_turn_rate, 0.01, 20.0);
  out.keyframe_distance = s.number("keyframe_distance", out.keyframe_distance, 0.0, 5.0);
  out.keyframe_angle = s.number("keyframe_angle", out.keyframe_angle, 0.0, 3.15);
  out.max_interval = s.number("max_interval", out.max_interval, 0.01, 60.0);
  if (out.final_gate > out.initial_gate) {
    s.error("final_gate", "must not be above initial_gate (the gate shrinks)");
  }
}

}  // namespace

void load_perception_section(ConfigReader& reader, perception::Params& out, std::string* leg_model) {
  ConfigSection s = reader.section("perception");
  const std::string model = s.string("leg_model", leg_model != nullptr ? *leg_model : "builtin");
  if (model.empty()) {
    s.error("leg_model", "must be builtin, none or the path of a leg model file");
  } else if (leg_model != nullptr) {
    *leg_model = model;
  }
  out.laser_mount.position.x = s.number("laser_x_m", out.laser_mount.position.x, -2.0, 2.0);
  out.laser_mount.position.y = s.number("laser_y_m", out.laser_mount.position.y, -2.0, 2.0);
  out.laser_mount.heading = core::deg_to_rad(
      s.number("laser_heading_deg", core::rad_to_deg(out.laser_mount.heading), -180.0, 180.0));
  load_segmentation(s.section("segmentation"), out.segmentation);
  load_legs(s.section("legs"), out.legs);
  load_tracker(s.section("tracker"), out.tracker);
  load_static_map(s.section("static_map"), out.static_map);
  load_player(s.section("player"), out.player);
  load_ego_motion(s.section("ego_motion"), out.ego_motion);
}

std::vector<ConfigError> apply_perception_overrides(std::span<const std::string> assignments,
                                                    perception::Params& params) {
  // Each "name=value" becomes the dotted TOML key "perception.name = value", so an override is parsed
  // and range-checked exactly as the file's [perception] section is.
  std::string text;
  for (const std::string& a : assignments) {
    const auto eq = a.find('=');
    if (eq == std::string::npos || eq == 0) {
      return {{"<override>", "expected name=value, got '" + a + "'", 0}};
    }
    text += "perception." + a.substr(0, eq) + " = " + a.substr(eq + 1) + "\n";
  }
  toml::table root;
  try {
    root = toml::parse(std::string_view(text), std::string_view("<override>"));
  } catch (const toml::parse_error& err) {
    return {
        {"<override>", std::string(err.description()), static_cast<std::uint32_t>(err.source().begin.line)}};
  }
  ConfigReader reader(root);
  load_perception_section(reader, params);
  reader.finish();
  return reader.errors();
}

}  // namespace robogame::config
