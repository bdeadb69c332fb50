// robogame-tool track: runs the person tracker on a recording and writes the confirmed people per scan.

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "app/cli/cli.hpp"
#include "app/config/config.hpp"
#include "app/leg_model/leg_model_file.hpp"
#include "app/recordings/recordings.hpp"
#include "app/robogame-tool/command.hpp"
#include "firmware/perception/ego_motion.hpp"
#include "firmware/perception/tracker.hpp"

namespace robogame::tool {
namespace {

constexpr const char* kDescription =
    "Runs the person tracker on a recording (laser CSV layout, or BreezySLAM .dat with its own wheel\n"
    "odometry) and writes t,track_id,x,y,vx,vy,heading in the laser frame, one row per confirmed person\n"
    "per scan (t copied from the scan). Without odometry (no --odometry, a laser CSV) the laser is taken\n"
    "as static (--ego-motion off, the default); --ego-motion auto matches the laser's motion scan to scan\n"
    "where there is no odometry and integrates it into the pose the tracker gets; on: also where odometry\n"
    "is given, which is then only compared with it (drift per metre and per radian on the summary's third\n"
    "line). ODOM.csv has lines\n"
    "t,x,y,heading (the base pose in the odometry frame, interpolated at each scan's t). Input files\n"
    "whose names end in .gz are read gzip-compressed.\n"
    "POSES.csv: t,x,y,heading,status,inliers,inlier_share,rms,constraint of the base pose handed to the\n"
    "tracker per scan (status: odometry, static, or the match's: matched, degenerate, predicted,\n"
    "no-reference; the match's numbers, 0 without one).\n"
    "LEGS.csv (for tuning): t,x,y,width,points,occluded,split,arc_mean,arc_std,log_odds of every leg\n"
    "candidate, laser frame.\n"
    "Parameters: the defaults, then the [perception] section of --config, then each --set, named as in\n"
    "that section (tracker.gate_base=0.4, static_map.enabled=false), checked as the file is.\n"
    "Every bad line is named on stderr and skipped, the first scan the tracker refuses too (the summary\n"
    "counts them all). A recording without a single scan the tracker could use is an error (exit 1).";

struct TrackOptions {
  std::string scans_path;
  std::string out_path;
  std::string odometry_path;
  std::string legs_path;
  std::string poses_path;
  // Off by default: on the one labelled real recording without odometry (general_tracking_moving_1) the
  // matched motion made the people's positions worse (MOTP 0.099 -> 0.120 m; docs/perception.md).
  std::string ego_motion = "off";
  std::string config_path;
  std::string leg_model_path = "builtin";
  std::vector<std::string> overrides;
};

// The matched motion against the given odometry, scan by scan: the error of each scan's relative motion
// summed over the run, per metre travelled and per radian turned by the odometry, and the end pose's.
struct DriftCheck {
  bool have_previous = false;
  core::Pose2 previous_odometry;
  core::Pose2 previous_matched;
  double travelled = 0.0;
  double turned = 0.0;
  double translation_error = 0.0;
  double rotation_error = 0.0;
  core::Pose2 first_odometry;
  core::Pose2 last_odometry;
  core::Pose2 last_matched;

  void add(const core::Pose2& odometry, const core::Pose2& matched) {
    if (have_previous) {
      const core::Pose2 truth = previous_odometry.relative(odometry);
      const core::Pose2 estimate = previous_matched.relative(matched);
      travelled += truth.position.norm();
      turned += std::fabs(truth.heading);
      translation_error += core::distance(truth.position, estimate.position);
      rotation_error += std::fabs(core::angle_difference(estimate.heading, truth.heading));
    } else {
      first_odometry = odometry;
    }
    have_previous = true;
    previous_odometry = last_odometry = odometry;
    previous_matched = last_matched = matched;
  }
  // The end pose's error with the matched path started at the odometry's first pose.
  core::Pose2 end_error() const {
    const core::Pose2 end = first_odometry.compose(last_matched);
    return last_odometry.relative(end);
  }
};

// Why the tracker refused a scan, in words for the error line.
const char* rejection_reason(perception::ScanStatus status) {
  return status == perception::ScanStatus::kTimeNotIncreasing
             ? "its time is not after the previous scan's"
             : "its geometry is unusable (beam count or angle increment)";
}

int run_track(const TrackOptions& o) {
  const std::string& scans_path = o.scans_path;
  const std::string& out_path = o.out_path;
  const std::string& legs_path = o.legs_path;
  const std::string& config_path = o.config_path;
  const std::string& leg_model_path = o.leg_model_path;
  std::string error;
  perception::Params params;
  if (!config_path.empty()) {
    const config::LoadResult loaded = config::load_config_file(config_path);
    for (const config::ConfigError& e : loaded.errors) {
      std::fprintf(stderr, "track: %s\n", config::format_error(config_path, e).c_str());
    }
    if (!loaded.ok()) {
      return 2;
    }
    params = loaded.config.controller.perception;
  }
  const std::vector<config::ConfigError> bad = config::apply_perception_overrides(o.overrides, params);
  for (const config::ConfigError& e : bad) {
    std::fprintf(stderr, "track: --set: %s: %s\n", e.key.c_str(), e.message.c_str());
  }
  if (!bad.empty()) {
    return 2;
  }
  auto leg_model = std::make_unique<perception::LegModel>();
  if (leg_model_path == "builtin") {
    params.leg_model = &leg_model::builtin_leg_model();
  } else if (leg_model_path != "none") {
    if (!leg_model::load_leg_model(leg_model_path, *leg_model, error)) {
      std::fprintf(stderr, "track: %s\n", error.c_str());
      return 2;
    }
    params.leg_model = leg_model.get();
  }
  recordings::RecordingReader reader;
  if (!reader.open(scans_path, error)) {
    std::fprintf(stderr, "track: %s\n", error.c_str());
    return 1;
  }
  recordings::OdometryTable odometry;
  const bool use_table = !o.odometry_path.empty();
  std::FILE* poses_out = o.poses_path.empty() ? nullptr : std::fopen(o.poses_path.c_str(), "w");
  if (!o.poses_path.empty() && poses_out == nullptr) {
    std::fprintf(stderr, "track: cannot write '%s': %s\n", o.poses_path.c_str(), std::strerror(errno));
    return 1;
  }
  if (poses_out != nullptr) {
    std::fprintf(
        poses_out,
        "# t,x,y,heading,status,inliers,inlier_share,rms,constraint (the base pose handed to the tracker)\n");
  }
  auto ego = std::make_unique<perception::EgoMotion>(params.ego_motion, params.laser_mount);
  DriftCheck drift;
  bool compared = false;
  bool matched_any = false;
  if (use_table && !odometry.load(o.odometry_path, error)) {
    std::fprintf(stderr, "track: %s\n", error.c_str());
    return 1;
  }
  std::FILE* out = std::fopen(out_path.c_str(), "w");
  if (out == nullptr) {
    std::fprintf(stderr, "track: cannot write '%s': %s\n", out_path.c_str(), std::strerror(errno));
    return 1;
  }
  std::fprintf(out, "# t,track_id,x,y,vx,vy,heading (laser frame)\n");

  std::FILE* legs_out = legs_path.empty() ? nullptr : std::fopen(legs_path.c_str(), "w");
  if (!legs_path.empty() && legs_out == nullptr) {
    std::fprintf(stderr, "track: cannot write '%s': %s\n", legs_path.c_str(), std::strerror(errno));
    std::fclose(out);
    return 1;
  }
  auto tracker = std::make_unique<perception::PersonTracker>(params);
  auto recorded = std::make_unique<recordings::RecordedScan>();
  std::vector<double> micros;
  std::set<std::uint32_t> ids;
  std::size_t scans = 0;
  std::size_t bad_lines = 0;
  std::size_t rejected = 0;
  std::size_t rows = 0;
  std::size_t scans_with_people = 0;
  for (;;) {
    if (!reader.next(*recorded, error)) {
      if (error.empty()) {
        break;
      }
      if (reader.read_failed()) {  // truncated or corrupt file: what follows cannot be read
        std::fprintf(stderr, "track: %s\n", error.c_str());
        std::fclose(out);
        if (legs_out != nullptr) {
          std::fclose(legs_out);
        }
        return 1;
      }
      std::fprintf(stderr, "track: %s: %s (line skipped)\n", scans_path.c_str(), error.c_str());
      ++bad_lines;
      continue;
    }
    core::Pose2 pose;
    const char* pose_source = "static";
    std::optional<core::Pose2> given;
    if (use_table) {
      given = odometry.at(recorded->t).value_or(core::Pose2{});
    } else if (recorded->has_odometry) {
      given = recorded->odometry;
    }
    const bool match = o.ego_motion == "on" || (o.ego_motion == "auto" && !given.has_value());
    const auto start = std::chrono::steady_clock::now();
    if (match) {
      pose = ego->advance(recorded->scan);
      matched_any = true;
      pose_source = perception::to_string(ego->latest().status);
    } else if (given.has_value()) {
      pose = *given;
      pose_source = "odometry";
    }
    const perception::ScanStatus status = tracker->process(recorded->scan, pose);
    if (match) {
      ego->exclude_tracked(*tracker);
    }
    const auto stop = std::chrono::steady_clock::now();
    if (match && given.has_value() && status == perception::ScanStatus::kOk) {
      drift.add(*given, pose);
      compared = true;
    }
    if (status != perception::ScanStatus::kOk) {
      if (rejected++ == 0) {  // the first one says why; the summary counts them all
        std::fprintf(stderr, "track: %s: line %d: scan at t %s refused: %s\n", scans_path.c_str(),
                     reader.line_number(), recorded->t_text.c_str(), rejection_reason(status));
      }
      continue;
    }
    ++scans;
    if (poses_out != nullptr) {
      const perception::MotionEstimate none;
      const perception::MotionEstimate& m = match ? ego->latest() : none;
      std::fprintf(poses_out, "%s,%.4f,%.4f,%.5f,%s,%d,%.3f,%.4f,%.4f\n", recorded->t_text.c_str(),
                   pose.position.x, pose.position.y, pose.heading, pose_source, m.inliers, m.inlier_share,
                   m.rms_residual, m.constraint);
    }
    micros.push_back(std::chrono::duration<double, std::micro>(stop - start).count());
    const core::Pose2& laser = tracker->laser_pose();
    if (legs_out != nullptr) {
      for (const perception::LegCandidate& l : tracker->legs()) {
        std::fprintf(legs_out, "%s,%.4f,%.4f,%.3f,%d,%d,%d,%.3f,%.3f,%.3f\n", recorded->t_text.c_str(),
                     l.position.x, l.position.y, l.width, l.last - l.first + 1, l.occluded ? 1 : 0,
                     l.from_split ? 1 : 0, l.arc_mean, l.arc_std, l.log_odds);
      }
    }
    if (!tracker->people().empty()) {
      ++scans_with_people;
    }
    for (const perception::PersonEstimate& p : tracker->people()) {
      const core::Vec2 pos = laser.inverse_transform(p.position);
      const core::Vec2 vel = core::rotate(p.velocity, -laser.heading);
      const double heading = core::wrap_angle(p.heading - laser.heading);
      std::fprintf(out, "%s,%u,%.4f,%.4f,%.4f,%.4f,%.4f\n", recorded->t_text.c_str(), p.track_id, pos.x,
                   pos.y, vel.x, vel.y, heading);
      ids.insert(p.track_id);
      ++rows;
    }
  }
  const bool write_ok = std::fclose(out) == 0 && (legs_out == nullptr || std::fclose(legs_out) == 0) &&
                        (poses_out == nullptr || std::fclose(poses_out) == 0);
  std::sort(micros.begin(), micros.end());
  const double median = micros.empty() ? 0.0 : micros[micros.size() / 2];
  const double worst = micros.empty() ? 0.0 : micros.back();
  const perception::TrackerCounters& c = tracker->counters();
  std::fprintf(
      stderr,
      "track: %zu scans (%zu rejected, %zu bad lines), %zu people (distinct ids), %zu rows, "
      "%zu scans with a person (%.2f %%)\n"
      "track: time per scan median %.1f us, worst %.1f us; births %llu, confirmations %llu, "
      "static legs %llu, dropped segments %llu legs %llu tracks %llu\n",
      scans, rejected, bad_lines, ids.size(), rows, scans_with_people,
      scans > 0 ? 100.0 * static_cast<double>(scans_with_people) / static_cast<double>(scans) : 0.0, median,
      worst, static_cast<unsigned long long>(c.births), static_cast<unsigned long long>(c.confirmations),
      static_cast<unsigned long long>(c.static_legs), static_cast<unsigned long long>(c.segments_dropped),
      static_cast<unsigned long long>(c.legs_dropped), static_cast<unsigned long long>(c.births_dropped));
  if (matched_any) {
    using perception::MatchStatus;
    std::fprintf(stderr,
                 "track: ego-motion: %llu matched, %llu degenerate, %llu predicted, %llu without reference",
                 static_cast<unsigned long long>(ego->count(MatchStatus::kMatched)),
                 static_cast<unsigned long long>(ego->count(MatchStatus::kDegenerate)),
                 static_cast<unsigned long long>(ego->count(MatchStatus::kPredicted)),
                 static_cast<unsigned long long>(ego->count(MatchStatus::kNoReference)));
    if (compared) {
      const core::Pose2 end = drift.end_error();
      std::fprintf(stderr,
                   "; against the odometry over %.2f m and %.2f rad: %.4f m per m, %.4f rad per rad "
                   "(scan to scan), end error %.3f m %.3f rad",
                   drift.travelled, drift.turned,
                   drift.travelled > 0.0 ? drift.translation_error / drift.travelled : 0.0,
                   drift.turned > 0.0 ? drift.rotation_error / drift.turned : 0.0, end.position.norm(),
                   std::fabs(end.heading));
    }
    std::fprintf(stderr, "\n");
  }
  if (!write_ok) {
    std::fprintf(stderr, "track: writing '%s' failed: %s\n", out_path.c_str(), std::strerror(errno));
    return 1;
  }
  if (scans == 0) {
    std::fprintf(stderr, "track: %s: no scan the tracker could use (%zu bad lines, %zu refused scans)\n",
                 scans_path.c_str(), bad_lines, rejected);
    return 1;
  }
  return 0;
}

CommandRun setup_track(CLI::App& command) {
  auto o = std::make_shared<TrackOptions>();
  command.footer(kDescription);
  command.add_option("--scans", o->scans_path, "the recording (laser CSV or BreezySLAM .dat)")
      ->option_text("FILE")
      ->required();
  command.add_option("--out", o->out_path, "the tracks CSV written")->option_text("TRACKS.csv")->required();
  command.add_option("--odometry", o->odometry_path, "the base's poses: t,x,y,heading")
      ->option_text("ODOM.csv");
  command
      .add_option("--ego-motion", o->ego_motion,
                  "the laser's motion matched scan to scan as the pose: off (default: the laser is static "
                  "where no odometry is given), auto (where the recording has no odometry and none is "
                  "given), on (always; compared with the odometry)")
      ->option_text("auto|on|off")
      ->check(cli::one_of({"auto", "on", "off"}));
  command.add_option("--poses", o->poses_path, "the pose handed to the tracker per scan")
      ->option_text("POSES.csv");
  command.add_option("--legs", o->legs_path, "every leg candidate written (for tuning)")
      ->option_text("LEGS.csv");
  command.add_option("--config", o->config_path, "the [perception] section of a robogame.toml")
      ->option_text("robogame.toml");
  command.add_option("--set", o->overrides, "one [perception] parameter (repeatable)")
      ->option_text("name=value")
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  command
      .add_option("--leg-model", o->leg_model_path,
                  "the leg classifier: a file, builtin (default: config/leg_model.txt built in) or none "
                  "(the hand-written leg tests)")
      ->option_text("FILE|builtin|none");
  return [o] { return run_track(*o); };
}

const CommandRegistration kRegistration{
    {"track", "run the person tracker on a laser recording, write tracks CSV", setup_track}};

}  // namespace
}  // namespace robogame::tool
