#include "firmware/controller/controller.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "firmware/core/angles.hpp"
#include "firmware/perception/tracker.hpp"

namespace robogame::controller {

namespace {
bool finite(const core::Pose2& p) {
  return std::isfinite(p.position.x) && std::isfinite(p.position.y) && std::isfinite(p.heading);
}
}  // namespace

Controller::Controller(const ControllerParams& params)
    : params_(params),
      owned_cases_(std::make_unique<cbr::DefaultCaseBase>(params.cbr)),
      cases_(owned_cases_.get()),
      tracker_(std::make_unique<perception::PersonTracker>(params.perception)),
      game_(params.game, params.field, params.roam, *cases_) {}

Controller::Controller(const ControllerParams& params, cbr::CaseBase& cases)
    : params_(params),
      cases_(&cases),
      tracker_(std::make_unique<perception::PersonTracker>(params.perception)),
      game_(params.game, params.field, params.roam, *cases_) {}

Controller::~Controller() = default;

std::uint32_t Controller::stale_reasons(const Inputs& in) const {
  std::uint32_t reasons = kStopNone;
  if (!in.laser.ok || core::age(in.now, in.laser.stamp) > params_.laser_timeout) {
    reasons |= kStopLaserStale;
  }
  if (!in.drives.ok || core::age(in.now, in.drives.stamp) > params_.drives_timeout) {
    reasons |= kStopDrivesStale;
  }
  if (!in.cup.ok || core::age(in.now, in.cup.stamp) > params_.cup_timeout) {
    reasons |= kStopCupStale;
  }
  if (in.loop_overrun) {
    reasons |= kStopLoopOverrun;
  }
  return reasons;
}

core::Pose2 Controller::pose_at_scan(const core::LaserScan& scan, const core::Pose2& fallback) {
  const PoseAt at = odometry_history_.pose_at(scan.stamp, fallback);
  switch (at.lookup) {
    case PoseLookup::kInterpolated:
      ++scan_pose_counters_.interpolated;
      break;
    case PoseLookup::kNewest:
      ++scan_pose_counters_.newest;
      break;
    case PoseLookup::kOldest:
      ++scan_pose_counters_.oldest;
      break;
    case PoseLookup::kEmpty:
      ++scan_pose_counters_.no_history;
      break;
  }
  return at.pose;
}

const perception::PersonEstimate* Controller::current_person(const Inputs& in, const core::Pose2& scan_pose) {
  const perception::PersonEstimate* p = in.person;
  if (p == nullptr) {
    if (in.new_scan != nullptr && in.laser.ok) {
      (void)tracker_->process(*in.new_scan, scan_pose);  // a refused scan is counted by the tracker
    }
    p = choose_player(in.now);
  }
  if (p == nullptr || p->track_id == 0 || core::age(in.now, p->stamp) > params_.person_timeout ||
      !std::isfinite(p->position.x) || !std::isfinite(p->position.y) || !std::isfinite(p->heading)) {
    return nullptr;
  }
  return p;
}

bool Controller::passed_over(const perception::PersonEstimate& person) const {
  // Within this of where a passed-over track was last seen, a new track is taken for the same person.
  constexpr double kSamePersonM = 0.6;
  return std::any_of(passed_over_.begin(), passed_over_.end(), [&](const PassedOver& p) {
    return p.track_id == person.track_id || core::distance(p.last_seen, person.position) < kSamePersonM;
  });
}

void Controller::pass_over(const perception::PersonEstimate& person, core::TimePoint now) {
  if (person.track_id == 0) {
    return;
  }
  for (PassedOver& p : passed_over_) {
    if (p.track_id == person.track_id) {
      p.last_seen = person.position;
      return;
    }
  }
  if (passed_over_.full()) {
    // The one that would expire first is forgotten first.
    std::size_t first = 0;
    for (std::size_t i = 1; i < passed_over_.size(); ++i) {
      if (passed_over_[i].until < passed_over_[first].until) {
        first = i;
      }
    }
    passed_over_.swap_remove(first);
  }
  (void)passed_over_.push_back(
      {person.track_id, now + params_.pass_over, person.position});  // room made above
}

const perception::PersonEstimate* Controller::choose_player(core::TimePoint now) {
  for (std::size_t i = passed_over_.size(); i-- > 0;) {
    if (now >= passed_over_[i].until) {
      passed_over_.swap_remove(i);
    }
  }
  // A passed-over person who is still tracked is followed, so that their new place is the one avoided.
  for (PassedOver& p : passed_over_) {
    for (const perception::PersonEstimate& q : tracker_->people()) {
      if (q.track_id == p.track_id) {
        p.last_seen = q.position;
      }
    }
  }
  const perception::PersonEstimate* p = tracker_->player();
  if (p != nullptr && !passed_over(*p)) {
    return p;
  }
  const perception::PersonEstimate* best = nullptr;
  double best_d = params_.perception.player.acquire_range;
  for (const perception::PersonEstimate& q : tracker_->people()) {
    const double d = core::distance(q.position, tracker_->laser_pose().position);
    if (!passed_over(q) && d < best_d) {
      best = &q;
      best_d = d;
    }
  }
  if (best != nullptr && tracker_->select_player(best->track_id)) {
    return tracker_->player();
  }
  return nullptr;
}

void Controller::collect_others(const Inputs& in, const perception::PersonEstimate* player) {
  others_robot_.clear();
  if (in.person != nullptr) {
    return;  // the player came from outside: the tracker did not run
  }
  for (const perception::PersonEstimate& q : tracker_->people()) {
    if ((player != nullptr && q.track_id == player->track_id) ||
        core::age(in.now, q.stamp) > params_.person_timeout) {
      continue;
    }
    const perception::PersonEstimate ahead = tracker_->predicted_at(q, in.now);
    if (std::isfinite(ahead.position.x) && std::isfinite(ahead.position.y)) {
      (void)others_robot_.push_back(in.odometry.inverse_transform(ahead.position));  // one slot per track
    }
  }
}

void Controller::collect_unseen(const Inputs& in) {
  unseen_robot_.clear();
  if (in.person != nullptr) {
    return;  // the player came from outside: the tracker did not run
  }
  sightings_.clear();
  for (const perception::PersonEstimate& q : tracker_->people()) {
    (void)sightings_.push_back({q.track_id, q.position, q.velocity, q.stamp});  // one slot per track
  }
  const motion::EnvelopeParams& e = params_.envelope;
  person_memory_.observe(e.people_memory, sightings_.span(), in.now);
  // Capacity for every candidate of a full memory.
  (void)person_memory_.append_unseen(e.people_memory, in.now, in.odometry, e.laser_half_fov_rad,
                                     e.robot_radius_m, unseen_robot_);
}

void Controller::update_obstacles(const Inputs& in, const perception::PersonEstimate* person,
                                  const core::Pose2& scan_pose) {
  std::optional<core::Vec2> person_robot;
  if (person != nullptr) {
    // The person where the scan saw them, in the robot frame of the scan (the points' frame).
    const perception::PersonEstimate at_scan = tracker_->predicted_at(*person, in.new_scan->stamp);
    person_robot = scan_pose.inverse_transform(at_scan.position);
  }
  // Kept in the robot frame of this scan with the odometry pose at its stamp, so that they stay put in
  // the world while the robot moves until the next scan. A scan whose geometry the table refuses has no
  // usable points (the tracker refuses it too).
  blind_memory_.on_new_scan(params_.envelope.memory, params_.envelope.laser_half_fov_rad,
                            obstacles_scan_.span(), obstacles_scan_odometry_, scan_pose, in.now);
  obstacles_scan_odometry_ = scan_pose;
  if (!obstacle_trig_.prepare(*in.new_scan)) {
    obstacles_scan_.clear();
    return;
  }
  (void)motion::collect_obstacles(params_.envelope, *in.new_scan, obstacle_trig_,
                                  params_.perception.laser_mount, person_robot, obstacles_scan_);
}

void Controller::move_obstacles_to(const core::Pose2& odometry) {
  // One rotation for all points: the scan's robot frame seen from the current one.
  const core::Pose2 rel = odometry.relative(obstacles_scan_odometry_);
  const double c = std::cos(rel.heading);
  const double s = std::sin(rel.heading);
  obstacles_robot_.clear();
  for (const core::Vec2 p : obstacles_scan_) {
    (void)obstacles_robot_.push_back(
        {rel.position.x + c * p.x - s * p.y, rel.position.y + s * p.x + c * p.y});  // same capacity
  }
  (void)blind_memory_.append_in_robot_frame(odometry, obstacles_robot_);  // room for a full memory
}

void Controller::feel_stall(const Inputs& in, bool drives_fresh, double dt) {
  if (!stall_.update(motion::StallParams{}, previous_command_, in.odometry, drives_fresh, dt)) {
    return;
  }
  core::FixedVector<core::Vec2, motion::StallDetector::kMaxFeltPoints> felt;
  (void)motion::StallDetector::felt_points(previous_command_, in.odometry,
                                           params_.envelope.laser_half_fov_rad,
                                           params_.envelope.robot_radius_m + 0.01, felt);  // room for all
  for (const core::Vec2 p : felt) {
    (void)blind_memory_.add_felt(p, in.now);  // a full memory counts the point dropped
  }
}

void Controller::step(const Inputs& in, Outputs& out) {
  out.events.clear();
  out.telemetry = Telemetry{};
  out.stop_reasons = stale_reasons(in);
  if (in.operator_hold) {
    out.stop_reasons |= kStopHeld;
  }

  double dt = 0.0;
  if (started_) {
    if (in.now >= last_now_) {
      dt = core::to_seconds(std::min(in.now - last_now_, params_.tick_period));
      last_now_ = in.now;
    } else {
      out.stop_reasons |= kStopBadInput;  // time went backwards: keep the old time, stop this tick
    }
  } else {
    last_now_ = in.now;
    started_ = true;
  }
  const bool odometry_ok = finite(in.odometry);
  if (!odometry_ok) {
    out.stop_reasons |= kStopBadInput;
  }
  if (odometry_ok && in.drives.ok) {
    (void)odometry_history_.add(in.drives.stamp, in.odometry);  // a repeated sample is not added again
  }
  if (odometry_ok) {
    feel_stall(in, (out.stop_reasons & kStopDrivesStale) == 0U, dt);
  }
  // The scan was taken before this tick (on the robot 60-80 ms): its points and legs belong to the pose
  // the base had then, not to this tick's.
  core::Pose2 scan_pose = in.odometry;
  if (odometry_ok && in.new_scan != nullptr) {
    scan_pose = pose_at_scan(*in.new_scan, in.odometry);
  }

  // The operator naming another player: whoever plays now is not them, so the game looks for the next.
  if (in.player_id != last_player_id_) {
    if (const perception::PersonEstimate* current = tracker_->player()) {
      pass_over(*current, in.now);
    }
    last_player_id_ = in.player_id;
  }
  const perception::PersonEstimate* person = odometry_ok ? current_person(in, scan_pose) : nullptr;
  if (odometry_ok) {
    collect_others(in, person);
    collect_unseen(in);
  } else {
    others_robot_.clear();
    unseen_robot_.clear();
  }
  game::GameInputs gi;
  gi.now = last_now_;
  gi.player_id = in.player_id;
  gi.cup_valid = (out.stop_reasons & kStopCupStale) == 0U;
  gi.ball_in_cup = in.ball_in_cup;
  gi.odometry = in.odometry;
  gi.swept_radius = params_.envelope.robot_radius_m + params_.envelope.corridor_margin_m;
  gi.held = in.operator_hold;
  gi.motion_refused = motion_refused_;
  if (person != nullptr) {
    // The person now, by the tracker's motion model from its latest scan (at most person_timeout ahead).
    const perception::PersonEstimate ahead = tracker_->predicted_at(*person, in.now);
    const bool ahead_ok =
        std::isfinite(ahead.position.x) && std::isfinite(ahead.position.y) && std::isfinite(ahead.heading);
    const perception::PersonEstimate& now_person = ahead_ok ? ahead : *person;
    gi.person_present = true;
    gi.person = core::Pose2{in.odometry.inverse_transform(now_person.position),
                            core::angle_difference(now_person.heading, in.odometry.heading)};
  }
  if (odometry_ok && in.new_scan != nullptr && (out.stop_reasons & kStopLaserStale) == 0U) {
    update_obstacles(in, person, scan_pose);
  }
  if (odometry_ok) {
    move_obstacles_to(in.odometry);
  } else {
    obstacles_robot_.clear();
  }
  gi.obstacles = obstacles_robot_.span();

  const core::Twist2 desired = game_.step(gi, out.events);
  // An offer not taken (or a person lost while approached): the next approach is to someone else.
  for (const game::GameEvent& e : out.events) {
    if (e.kind == game::EventKind::kStateChanged && e.from == game::State::kApproach &&
        e.to == game::State::kRoam && person != nullptr) {
      pass_over(*person, in.now);
    }
  }

  out.case_changes = hand_out_case_changes();

  std::uint32_t flags = 0;
  if (out.stop_reasons != kStopNone) {
    // Every stop reason, the operator's hold included, stops on this tick: the drives get zero setpoints
    // on any stop reason anyway (app/robogame), so a ramp down here would never reach them. The next
    // tick without one ramps up from this zero.
    out.command = core::Twist2{};
    motion_refused_ = false;
  } else {
    motion::EnvelopeContext ctx;
    if (gi.person_present) {
      ctx.person = gi.person.position;
    }
    ctx.obstacles = obstacles_robot_.span();
    ctx.others = others_robot_.span();
    ctx.unseen = unseen_robot_.span();
    const motion::ShapedCommand shaped = motion::shape_command(
        params_.limits, params_.model, params_.envelope, ctx, previous_command_, desired, dt);
    out.command = shaped.twist;
    flags = shaped.flags;
    // Refused: the envelope cut a wanted motion to under a quarter (a stop on a stop reason is not the
    // envelope's refusal and does not count).
    constexpr double kWantedMinSpeed = 0.05;
    constexpr std::uint32_t kEnvelopeCuts = motion::kEnvObstacleStop | motion::kEnvObstacleSlow |
                                            motion::kEnvPersonApproach | motion::kEnvUnseenPerson;
    const double wanted = desired.linear().norm();
    motion_refused_ = wanted >= kWantedMinSpeed && (flags & kEnvelopeCuts) != 0U &&
                      shaped.twist.linear().norm() < 0.25 * wanted;
    if ((flags & motion::kShapeEnvelopeOverride) != 0U) {
      ++envelope_overrides_;
    }
  }
  previous_command_ = out.command;
  out.wheel_rpm = motion::wheels_from_twist(params_.model, out.command);

  Telemetry& t = out.telemetry;
  t.state = game_.state();
  t.avoid_ends_game = game_.avoid_ends_game();
  t.psi = game_.psi();
  t.mean_psi = static_cast<float>(cases_->mean_psi());
  t.game_id = game_.game_id();
  t.period = game_.period();
  t.period_elapsed_s = game_.period_elapsed_s(last_now_);
  t.case_id = game_.state() == game::State::kEvaluate ? game_.current_case() : 0;
  t.case_count = static_cast<std::uint32_t>(cases_->size());
  t.pending_case_changes = static_cast<std::uint32_t>(cases_->pending_changes());
  t.person_present = gi.person_present;
  t.person_distance_m = gi.person_present ? gi.person.position.norm() : 0.0;
  t.person = gi.person_present ? gi.person : core::Pose2{};
  t.person_track_id = person != nullptr ? person->track_id : 0;
  t.person_odometry = person != nullptr ? person->position : core::Vec2{};
  t.ball_in_cup = game_.ball_in_cup();
  t.obstacle_points = static_cast<std::uint32_t>(obstacles_robot_.size());
  t.shape_flags = flags;
  t.desired = desired;
  t.transitions = game_.counters().transitions;
  t.envelope_overrides = envelope_overrides_;
  t.events_dropped = game_.counters().events_dropped;

  // The hold shows as paused, not as a fault: a fault's delay then starts only once something else stops.
  face_.step({last_now_, t.state, t.avoid_ends_game, t.person_present, t.person_distance_m,
              out.stop_reasons & ~kStopHeld, in.operator_hold, out.events.span()},
             out.face);
}

std::span<const cbr::CaseChange> Controller::hand_out_case_changes() {
  const game::GameCounters& g = game_.counters();
  const std::uint64_t periods = g.periods_positive + g.periods_negative;
  if (periods == periods_handed_out_ && !case_changes_carried_) {
    return {};  // between periods the changes (new cases) wait for the period's end
  }
  periods_handed_out_ = periods;
  return export_remaining_case_changes();
}

std::span<const cbr::CaseChange> Controller::export_remaining_case_changes() {
  const std::size_t n = cases_->export_changes(case_changes_);
  // A tick adds at most two changes (a new case and the one it evicted) against kCaseChangesPerTick out:
  // a carry-over ends within a few ticks.
  case_changes_carried_ = cases_->pending_changes() > 0;
  return {case_changes_.data(), n};
}

}  // namespace robogame::controller
