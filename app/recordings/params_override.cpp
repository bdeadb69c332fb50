#include "app/recordings/params_override.hpp"

#include <cstdio>
#include <cstdlib>

namespace robogame::recordings {

namespace {

enum class Kind { kDouble, kInt, kBool };

struct Entry {
  const char* name;
  Kind kind;
  void* (*field)(perception::Params&);
};

// Generated from params.hpp: one entry per field.
const Entry kEntries[] = {
    {"segmentation.jump_base", Kind::kDouble,
     [](perception::Params& p) -> void* { return &p.segmentation.jump_base; }},
    {"segmentation.jump_per_metre", Kind::kDouble,
     [](perception::Params& p) -> void* { return &p.segmentation.jump_per_metre; }},
    {"segmentation.max_gap_beams", Kind::kInt,
     [](perception::Params& p) -> void* { return &p.segmentation.max_gap_beams; }},
    {"segmentation.max_range", Kind::kDouble,
     [](perception::Params& p) -> void* { return &p.segmentation.max_range; }},
    {"legs.min_points", Kind::kInt, [](perception::Params& p) -> void* { return &p.legs.min_points; }},
    {"legs.min_width", Kind::kDouble, [](perception::Params& p) -> void* { return &p.legs.min_width; }},
    {"legs.max_width", Kind::kDouble, [](perception::Params& p) -> void* { return &p.legs.max_width; }},
    {"legs.max_occluded_width", Kind::kDouble,
     [](perception::Params& p) -> void* { return &p.legs.max_occluded_width; }},
    {"legs.merged_min_width", Kind::kDouble,
     [](perception::Params& p) -> void* { return &p.legs.merged_min_width; }},
    {"legs.merged_max_width", Kind::kDouble,
     [](perception::Params& p) -> void* { return &p.legs.merged_max_width; }},
    {"legs.iav_min_points", Kind::kInt,
     [](perception::Params& p) -> void* { return &p.legs.iav_min_points; }},
    {"legs.iav_drop_ends_above", Kind::kInt,
     [](perception::Params& p) -> void* { return &p.legs.iav_drop_ends_above; }},
    {"legs.iav_mean_min", Kind::kDouble, [](perception::Params& p) -> void* { return &p.legs.iav_mean_min; }},
    {"legs.iav_mean_max", Kind::kDouble, [](perception::Params& p) -> void* { return &p.legs.iav_mean_max; }},
    {"legs.iav_std_max", Kind::kDouble, [](perception::Params& p) -> void* { return &p.legs.iav_std_max; }},
    {"legs.line_mean_tol", Kind::kDouble,
     [](perception::Params& p) -> void* { return &p.legs.line_mean_tol; }},
    {"legs.line_std_max", Kind::kDouble, [](perception::Params& p) -> void* { return &p.legs.line_std_max; }},
    {"legs.leg_radius", Kind::kDouble, [](perception::Params& p) -> void* { return &p.legs.leg_radius; }},
    {"tracker.gate_base", Kind::kDouble, [](perception::Params& p) -> void* { return &p.tracker.gate_base; }},
    {"tracker.gate_max", Kind::kDouble, [](perception::Params& p) -> void* { return &p.tracker.gate_max; }},
    {"tracker.gate_missing_cost", Kind::kDouble,
     [](perception::Params& p) -> void* { return &p.tracker.gate_missing_cost; }},
    {"tracker.pair_max_distance", Kind::kDouble,
     [](perception::Params& p) -> void* { return &p.tracker.pair_max_distance; }},
    {"tracker.birth_pair_max_distance", Kind::kDouble,
     [](perception::Params& p) -> void* { return &p.tracker.birth_pair_max_distance; }},
    {"tracker.birth_from_single_leg", Kind::kBool,
     [](perception::Params& p) -> void* { return &p.tracker.birth_from_single_leg; }},
    {"tracker.min_track_separation", Kind::kDouble,
     [](perception::Params& p) -> void* { return &p.tracker.min_track_separation; }},
    {"tracker.merge_distance", Kind::kDouble,
     [](perception::Params& p) -> void* { return &p.tracker.merge_distance; }},
    {"tracker.confirm_hits", Kind::kInt,
     [](perception::Params& p) -> void* { return &p.tracker.confirm_hits; }},
    {"tracker.confirm_min_travel", Kind::kDouble,
     [](perception::Params& p) -> void* { return &p.tracker.confirm_min_travel; }},
    {"tracker.confirm_min_straightness", Kind::kDouble,
     [](perception::Params& p) -> void* { return &p.tracker.confirm_min_straightness; }},
    {"tracker.confirm_min_speed", Kind::kDouble,
     [](perception::Params& p) -> void* { return &p.tracker.confirm_min_speed; }},
    {"tracker.confirm_max_age", Kind::kInt,
     [](perception::Params& p) -> void* { return &p.tracker.confirm_max_age; }},
    {"tracker.tentative_miss_limit", Kind::kInt,
     [](perception::Params& p) -> void* { return &p.tracker.tentative_miss_limit; }},
    {"tracker.confirmed_miss_limit", Kind::kInt,
     [](perception::Params& p) -> void* { return &p.tracker.confirmed_miss_limit; }},
    {"tracker.max_position_sigma", Kind::kDouble,
     [](perception::Params& p) -> void* { return &p.tracker.max_position_sigma; }},
    {"tracker.heading_min_speed", Kind::kDouble,
     [](perception::Params& p) -> void* { return &p.tracker.heading_min_speed; }},
    {"tracker.max_scan_interval", Kind::kDouble,
     [](perception::Params& p) -> void* { return &p.tracker.max_scan_interval; }},
    {"tracker.kalman.sigma_acceleration", Kind::kDouble,
     [](perception::Params& p) -> void* { return &p.tracker.kalman.sigma_acceleration; }},
    {"tracker.kalman.sigma_measurement_pair", Kind::kDouble,
     [](perception::Params& p) -> void* { return &p.tracker.kalman.sigma_measurement_pair; }},
    {"tracker.kalman.sigma_measurement_single", Kind::kDouble,
     [](perception::Params& p) -> void* { return &p.tracker.kalman.sigma_measurement_single; }},
    {"tracker.kalman.initial_speed_sigma", Kind::kDouble,
     [](perception::Params& p) -> void* { return &p.tracker.kalman.initial_speed_sigma; }},
    {"tracker.kalman.velocity_damping_per_miss", Kind::kDouble,
     [](perception::Params& p) -> void* { return &p.tracker.kalman.velocity_damping_per_miss; }},
    {"static_map.enabled", Kind::kBool, [](perception::Params& p) -> void* { return &p.static_map.enabled; }},
    {"static_map.cell_size", Kind::kDouble,
     [](perception::Params& p) -> void* { return &p.static_map.cell_size; }},
    {"static_map.static_score", Kind::kInt,
     [](perception::Params& p) -> void* { return &p.static_map.static_score; }},
    {"static_map.max_score", Kind::kInt,
     [](perception::Params& p) -> void* { return &p.static_map.max_score; }},
    {"static_map.max_static_fraction", Kind::kDouble,
     [](perception::Params& p) -> void* { return &p.static_map.max_static_fraction; }},
    {"player.acquire_range", Kind::kDouble,
     [](perception::Params& p) -> void* { return &p.player.acquire_range; }},
    {"player.reacquire_radius", Kind::kDouble,
     [](perception::Params& p) -> void* { return &p.player.reacquire_radius; }},
    {"player.reacquire_time", Kind::kDouble,
     [](perception::Params& p) -> void* { return &p.player.reacquire_time; }},
    {"player.player_miss_limit", Kind::kInt,
     [](perception::Params& p) -> void* { return &p.player.player_miss_limit; }},
};

}  // namespace

bool set_perception_param(perception::Params& params, std::string_view assignment, std::string& error) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos) {
    error = "expected name=value, got '" + std::string(assignment) + "'";
    return false;
  }
  const std::string name(assignment.substr(0, eq));
  const std::string value(assignment.substr(eq + 1));
  char* end = nullptr;
  const double v = std::strtod(value.c_str(), &end);
  if (value.empty() || end != value.c_str() + value.size()) {
    error = "value of '" + name + "' is not a number: '" + value + "'";
    return false;
  }
  for (const Entry& e : kEntries) {
    if (name == e.name) {
      void* f = e.field(params);
      switch (e.kind) {
        case Kind::kDouble:
          *static_cast<double*>(f) = v;
          break;
        case Kind::kInt:
          *static_cast<int*>(f) = static_cast<int>(v);
          break;
        case Kind::kBool:
          *static_cast<bool*>(f) = v != 0.0;
          break;
      }
      return true;
    }
  }
  error = "unknown perception parameter '" + name + "'";
  return false;
}

std::string describe_perception_params(const perception::Params& params) {
  perception::Params copy = params;
  std::string out;
  char buf[160];
  for (const Entry& e : kEntries) {
    void* f = e.field(copy);
    switch (e.kind) {
      case Kind::kDouble:
        std::snprintf(buf, sizeof buf, "%s=%g\n", e.name, *static_cast<double*>(f));
        break;
      case Kind::kInt:
        std::snprintf(buf, sizeof buf, "%s=%d\n", e.name, *static_cast<int*>(f));
        break;
      case Kind::kBool:
        std::snprintf(buf, sizeof buf, "%s=%d\n", e.name, *static_cast<bool*>(f) ? 1 : 0);
        break;
    }
    out += buf;
  }
  return out;
}

}  // namespace robogame::recordings
