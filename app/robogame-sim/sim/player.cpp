#include "app/robogame-sim/sim/player.hpp"

#include <algorithm>
#include <cmath>

namespace robogame::sim {
namespace {

// A robot standing this near for this long draws a wandering player to it.
constexpr double kCuriousRange = 3.0;
constexpr double kCuriousAfterS = 6.0;
// The player sets off after the robot only once it has stopped backing away (slower than this, m/s): one
// does not run after a robot that is still retreating.
constexpr double kSettledSpeed = 0.08;
// A waiting player takes the robot's offer once it has lasted this long.
constexpr double kWaitingAcceptAfterS = 1.0;

// The effort of the two ends of the scale: the median walking the ball is worth in one period (m) and the
// spread of its logarithm. With the play parts below they are set so that training an empty base ends near
// the paper's mean PSI (0.25 unskilled, 0.74 skilled: docs/experiments.md, "Calibrating the presets").
constexpr double kUnskilledEffortM = 0.5;
constexpr double kUnskilledEffortSpread = 0.7;
constexpr double kSkilledEffortM = 5.0;
constexpr double kSkilledEffortSpread = 0.6;

double lerp(double a, double b, double s) {
  return a + (b - a) * s;
}

// Between two positive values on the log scale (a skill of 0.5 gets the geometric mean); linearly when
// either is 0.
double log_lerp(double a, double b, double s) {
  return a > 0.0 && b > 0.0 ? std::exp(lerp(std::log(a), std::log(b), s)) : lerp(a, b, s);
}

}  // namespace

SkillParts unskilled_parts() {
  SkillParts p;
  p.walking_speed = 0.45;
  p.reaction_time = 0.8;
  // Reach 0.5 m (was 0.4): on the effort model's first version the unskilled bases trained 0.21 at 0.4 m and
  // 0.26 at 0.5 m, today 0.27 (docs/experiments.md, "Calibrating the presets").
  p.reach_m = 0.50;
  // Attention: pauses of 1 s in half of the chase's seconds.
  p.persistence = 0.5;
  p.effort_m = kUnskilledEffortM;
  p.effort_spread = kUnskilledEffortSpread;
  // Up to handing the ball back at once: the challenge decides, not a schedule.
  p.periods_needed = 0.0;
  p.handback_spread = 0.0;
  p.pickup_s = 2.0;
  return p;
}

SkillParts skilled_parts() {
  SkillParts p;
  p.walking_speed = 1.0;
  p.reaction_time = 0.25;
  p.reach_m = 0.55;
  p.persistence = 0.95;
  p.effort_m = kSkilledEffortM;
  p.effort_spread = kSkilledEffortSpread;
  p.periods_needed = 0.0;
  p.handback_spread = 0.0;
  p.pickup_s = 0.5;
  return p;
}

SkillParts waiting_parts() {
  SkillParts p = skilled_parts();
  p.waits = true;
  return p;
}

core::Pose2 random_waiting_pose(const Scene& scene, core::Vec2 away_from, double min_distance_m,
                                std::uint64_t seed) {
  constexpr double kClear = 0.7;
  Rng rng(seed ^ 0x5851F42D4C957F2DULL);
  for (int i = 0; i < 200; ++i) {
    const core::Vec2 p{rng.uniform(kClear, scene.width_m - kClear),
                       rng.uniform(kClear, scene.depth_m - kClear)};
    const double heading = rng.uniform(-core::kPi, core::kPi);
    if (!scene.collides(p, kClear) && core::distance(p, away_from) >= min_distance_m) {
      return {p, heading};
    }
  }
  return {{scene.width_m / 2, scene.depth_m / 2}, 0.0};
}

SkillParts parts_at(double skill) {
  const double s = std::clamp(skill, 0.0, 1.0);
  const SkillParts a = unskilled_parts();
  const SkillParts b = skilled_parts();
  SkillParts p;
  p.walking_speed = lerp(a.walking_speed, b.walking_speed, s);
  p.reaction_time = lerp(a.reaction_time, b.reaction_time, s);
  p.reach_m = lerp(a.reach_m, b.reach_m, s);
  p.persistence = lerp(a.persistence, b.persistence, s);
  p.effort_m = log_lerp(a.effort_m, b.effort_m, s);
  p.effort_spread = lerp(a.effort_spread, b.effort_spread, s);
  p.periods_needed = log_lerp(a.periods_needed, b.periods_needed, s);
  p.handback_spread = lerp(a.handback_spread, b.handback_spread, s);
  p.pickup_s = lerp(a.pickup_s, b.pickup_s, s);
  return p;
}

std::optional<PlayerPreset> parse_preset(std::string_view name) {
  if (name == "unskilled")
    return PlayerPreset::kUnskilled;
  if (name == "skilled")
    return PlayerPreset::kSkilled;
  if (name == "improving")
    return PlayerPreset::kImproving;
  if (name == "declining")
    return PlayerPreset::kDeclining;
  if (name == "sideways")
    return PlayerPreset::kSideways;
  if (name == "schedule")
    return PlayerPreset::kSchedule;
  if (name == "waiting")
    return PlayerPreset::kWaiting;
  return std::nullopt;
}

std::string_view preset_name(PlayerPreset p) {
  switch (p) {
    case PlayerPreset::kUnskilled:
      return "unskilled";
    case PlayerPreset::kSkilled:
      return "skilled";
    case PlayerPreset::kImproving:
      return "improving";
    case PlayerPreset::kDeclining:
      return "declining";
    case PlayerPreset::kSideways:
      return "sideways";
    case PlayerPreset::kSchedule:
      return "schedule";
    case PlayerPreset::kWaiting:
      return "waiting";
  }
  return "?";
}

SkillParts parts_for_game(PlayerPreset preset, int game, int games) {
  const double progress = games > 1 ? static_cast<double>(game) / static_cast<double>(games - 1) : 1.0;
  switch (preset) {
    case PlayerPreset::kUnskilled:
      return unskilled_parts();
    case PlayerPreset::kSkilled:
      return skilled_parts();
    case PlayerPreset::kImproving:
      return parts_at(progress);
    case PlayerPreset::kDeclining:
      return parts_at(1.0 - progress);
    case PlayerPreset::kSideways: {
      SkillParts p = skilled_parts();
      p.sideways = true;
      return p;
    }
    case PlayerPreset::kSchedule: {
      // Section 4.4: the first 10 of 50 games (a fifth, for other session lengths) need 4 evaluation
      // periods, the rest 1. Only the scripted part changes, so the change of behaviour is the paper's.
      SkillParts p = skilled_parts();
      p.periods_needed = game < std::max(1, games / 5) ? 3.5 : 0.3;
      p.handback_spread = 0.0;
      p.effort_m = kUnlimitedEffortM;
      p.effort_spread = 0.0;
      p.pickup_s = 0.0;
      return p;
    }
    case PlayerPreset::kWaiting:
      return waiting_parts();
  }
  return skilled_parts();
}

std::string_view phase_name(PlayerPhase p) {
  switch (p) {
    case PlayerPhase::kWandering:
      return "wandering";
    case PlayerPhase::kTaking:
      return "taking";
    case PlayerPhase::kRetreating:
      return "retreating";
    case PlayerPhase::kChasing:
      return "chasing";
    case PlayerPhase::kLeaving:
      return "leaving";
  }
  return "?";
}

PlayerModel::PlayerModel(const SkillParts& parts, std::uint64_t seed) : parts_(parts), rng_(seed) {}

void PlayerModel::on_ball_taken(double t) {
  // Drawn only when there is a spread, so that a fixed schedule leaves the random stream as it was.
  handback_factor_ = parts_.handback_spread > 0.0 ? std::exp(rng_.normal(parts_.handback_spread)) : 1.0;
  at_cup_since_ = -1.0;
  phase_ = PlayerPhase::kRetreating;
  phase_since_ = t;
  taken_at_ = t;
  sideways_done_ = false;
  pause_until_ = 0.0;
  effort_period_ = -1;
  going_ = false;
}

double PlayerModel::judged_gap(double robot_distance, double hand_distance, double receding_speed,
                               double reaction_time) {
  return std::max(0.0, robot_distance - hand_distance) + reaction_time * std::max(0.0, receding_speed);
}

bool PlayerModel::start_effort_period(const PlayerView& view) {
  const double since_escape = view.t - taken_at_ - view.avoid_s;
  const int period = since_escape > 0.0 && view.evaluation_period_s > 0.0
                         ? static_cast<int>(since_escape / view.evaluation_period_s)
                         : 0;
  if (period == effort_period_) {
    return false;
  }
  effort_period_ = period;
  going_ = false;
  // Drawn only when there is a spread, so that a fixed effort leaves the random stream as it was.
  effort_left_ = parts_.effort_spread > 0.0 ? parts_.effort_m * std::exp(rng_.normal(parts_.effort_spread))
                                            : parts_.effort_m;
  return true;
}

PlayerAction PlayerModel::hold_distance(const PlayerView& view, const Scene& scene, core::Vec2 robot_seen,
                                        double distance) {
  // Side to side, never standing long: a person who stands still for seconds beside a standing robot is
  // easily lost by the tracker, and players waiting for their chance shift about.
  if (view.t >= next_standoff_change_) {
    next_standoff_change_ = view.t + rng_.uniform(2.0, 5.0);
    bearing_offset_ = (bearing_offset_ > 0.0 ? -1.0 : 1.0) * rng_.uniform(0.15, 0.4);
  }
  const core::Vec2 from_robot = view.self.position - robot_seen;
  const core::Vec2 target =
      clear_point(view, scene, robot_seen, from_robot.angle() + bearing_offset_, distance);
  PlayerAction a = walk_to(view, target, 0.5 * parts_.walking_speed, 0.1);
  a.facing = (robot_seen - view.self.position).angle();
  return a;
}

void PlayerModel::on_game_given_up(double t) {
  putting_back_ = true;
  if (phase_ != PlayerPhase::kRetreating) {
    phase_ = PlayerPhase::kChasing;
    phase_since_ = t;
  }
  pause_until_ = 0.0;
}

void PlayerModel::on_ball_returned(double t) {
  putting_back_ = false;
  phase_ = PlayerPhase::kLeaving;
  phase_since_ = t;
  have_waypoint_ = false;
}

core::Vec2 PlayerModel::delayed_robot(const PlayerView& view) {
  robot_history_.emplace_back(view.t, view.robot.position);
  const double horizon = view.t - parts_.reaction_time;
  while (robot_history_.size() > 1 && robot_history_[1].first <= horizon) {
    robot_history_.pop_front();
  }
  return robot_history_.front().second;
}

core::Vec2 PlayerModel::random_point(const Scene& scene) {
  for (int i = 0; i < 50; ++i) {
    const core::Vec2 p{rng_.uniform(0.6, scene.width_m - 0.6), rng_.uniform(0.6, scene.depth_m - 0.6)};
    if (!scene.collides(p, 0.5)) {
      return p;
    }
  }
  return {scene.width_m / 2, scene.depth_m / 2};
}

core::Vec2 PlayerModel::clear_point(const PlayerView& view, const Scene& scene, core::Vec2 centre,
                                    double bearing, double distance) const {
  for (const double turn :
       {0.0, 0.3, -0.3, 0.6, -0.6, 0.9, -0.9, 1.2, -1.2, 1.6, -1.6, 2.0, -2.0, 2.6, -2.6}) {
    const core::Vec2 p = centre + core::unit_vector(bearing + turn) * distance;
    if (scene.inside(p, view.keep_clear_m) && !scene.collides(p, view.keep_clear_m)) {
      return p;
    }
  }
  return centre + core::unit_vector(bearing) * distance;
}

PlayerAction PlayerModel::wait_in_place(const PlayerView& view) {
  if (!waiting_) {
    waiting_at_ = view.self;
    waiting_ = true;
  }
  // The weight shifts from foot to foot: 1 cm to the side and back every 4 s, kept on the spot.
  constexpr double kSway = 0.01;
  constexpr double kSwayRate = core::kTwoPi / 4.0;
  const core::Vec2 side = core::unit_vector(waiting_at_.heading + core::kPi / 2);
  const core::Vec2 target = waiting_at_.position + side * (kSway * std::sin(kSwayRate * view.t));
  PlayerAction a;
  a.velocity =
      side * (kSway * kSwayRate * std::cos(kSwayRate * view.t)) + (target - view.self.position) * 2.0;
  a.facing = waiting_at_.heading;
  return a;
}

PlayerAction PlayerModel::walk_to(const PlayerView& view, core::Vec2 target, double speed,
                                  double stop_distance) const {
  PlayerAction a;
  const core::Vec2 d = target - view.self.position;
  const double dist = d.norm();
  a.facing = dist > 1e-6 ? d.angle() : view.self.heading;
  if (dist > stop_distance) {
    // Slow down over the last 0.3 m so that the person does not overshoot.
    const double v = std::min(speed, 2.0 * (dist - stop_distance) + 0.05);
    a.velocity = d * (v / dist);
  }
  return a;
}

PlayerAction PlayerModel::decide(const PlayerView& view, const Scene& scene, double dt) {
  // Walked since the last tick, and how fast the robot moves away from the player.
  const double walked = have_last_ ? core::distance(view.self.position, last_self_) : 0.0;
  double receding = 0.0;
  if (have_last_ && dt > 0.0) {
    const core::Vec2 from_self = view.robot.position - view.self.position;
    const double n = from_self.norm();
    if (n > 1e-6) {
      receding = (view.robot.position - last_robot_).dot(from_self) / (n * dt);
    }
  }
  last_self_ = view.self.position;
  last_robot_ = view.robot.position;
  have_last_ = true;
  const core::Vec2 robot_seen = delayed_robot(view);
  const double robot_distance = core::distance(view.self.position, view.robot.position);
  const double hand_distance = view.robot_radius + parts_.reach_m;
  PlayerAction a;
  a.facing = view.self.heading;
  stepping_sideways_ = false;

  if (view.holding_ball && phase_ != PlayerPhase::kRetreating && phase_ != PlayerPhase::kChasing) {
    on_ball_taken(view.t);
  }
  if (parts_.waits && phase_ == PlayerPhase::kWandering) {
    a = wait_in_place(view);
    // The invitation is the robot coming up and offering the ball for a while; nothing else moves them
    // (a roaming robot slows below the offering speed for a moment at every turn it starts or ends).
    const bool invited = view.robot_offers && robot_distance < 1.6;
    if (!invited) {
      offered_since_ = -1.0;
    } else if (offered_since_ < 0.0) {
      offered_since_ = view.t;
    }
    if (invited && view.t - offered_since_ >= kWaitingAcceptAfterS) {
      offered_since_ = -1.0;
      phase_ = PlayerPhase::kTaking;
      phase_since_ = view.t;
      offered_last_ = view.t;
      waiting_ = false;
    }
    return a;
  }
  const bool walking_about = phase_ == PlayerPhase::kWandering || phase_ == PlayerPhase::kLeaving;
  if (!walking_about || core::distance(view.self.position, progress_from_) > kProgressM) {
    progress_from_ = view.self.position;
    progress_since_ = view.t;
  }
  switch (phase_) {
    case PlayerPhase::kLeaving:
    case PlayerPhase::kWandering: {
      // Held up on the way (pressed against a chair between its legs, say): after a while another point.
      const bool held_up = have_waypoint_ && view.t - progress_since_ > kHeldUpS;
      if (!have_waypoint_ || held_up || core::distance(view.self.position, waypoint_) < 0.3) {
        progress_from_ = view.self.position;
        progress_since_ = view.t;
        // Leaving: a point away from the robot; wandering: anywhere.
        waypoint_ = random_point(scene);
        for (int i = 0; i < 10 && phase_ == PlayerPhase::kLeaving &&
                        core::distance(waypoint_, view.robot.position) < 2.5;
             ++i) {
          waypoint_ = random_point(scene);
        }
        have_waypoint_ = true;
        if (phase_ == PlayerPhase::kLeaving && view.t - phase_since_ > 1.0) {
          phase_ = PlayerPhase::kWandering;
          phase_since_ = view.t;
        }
      }
      a = walk_to(view, waypoint_, phase_ == PlayerPhase::kLeaving ? 0.7 : 0.4, 0.2);
      // A player who is not busy with the robot accepts the invitation when the robot comes close and
      // faces them (the robot approaches; the player does not run after a roaming robot). A robot that
      // stands waiting nearby for a while (perhaps for someone else, or a post it took for a person) makes
      // the player curious: they go round to its front, where it offers the ball if it is offering.
      const bool waiting_nearby = view.robot_still && robot_distance < kCuriousRange;
      if (!waiting_nearby) {
        robot_still_since_ = -1.0;
      } else if (robot_still_since_ < 0.0) {
        robot_still_since_ = view.t;
      }
      const bool curious = waiting_nearby && view.t - robot_still_since_ > kCuriousAfterS;
      if (phase_ == PlayerPhase::kWandering && view.t - phase_since_ > 2.0 &&
          ((view.robot_offers && robot_distance < 1.6) || curious)) {
        phase_ = PlayerPhase::kTaking;
        phase_since_ = view.t;
        offered_last_ = view.t;
        robot_still_since_ = -1.0;
      }
      break;
    }
    case PlayerPhase::kTaking: {
      // To the robot's front, where the cup is offered.
      const core::Vec2 front =
          view.robot.position + core::unit_vector(view.robot.heading) * (hand_distance * 0.8);
      a = walk_to(view, front, 0.5, 0.05);
      if (robot_distance <= hand_distance) {
        a.facing = (view.robot.position - view.self.position).angle();
      }
      // At the cup the player takes a moment (pickup_s) before the ball comes out.
      const bool at_cup = robot_distance <= hand_distance;
      if (!at_cup) {
        at_cup_since_ = -1.0;
      } else if (at_cup_since_ < 0.0) {
        at_cup_since_ = view.t;
        pickup_wait_ = parts_.pickup_s > 0.0 ? parts_.pickup_s * rng_.uniform(0.5, 1.5) : 0.0;
      }
      a.offer_hand = at_cup && view.t - at_cup_since_ >= pickup_wait_;
      if (view.robot_offers) {
        offered_last_ = view.t;
      }
      // The robot turned away or left: it was not an invitation after all.
      if (robot_distance > 3.5 || view.t - offered_last_ > 2.0) {
        phase_ = PlayerPhase::kWandering;
        phase_since_ = view.t;
        have_waypoint_ = false;
      }
      break;
    }
    case PlayerPhase::kRetreating: {
      // A step back with the ball while the robot escapes, then the chase.
      const core::Vec2 away = view.self.position - view.robot.position;
      const double n = away.norm();
      if (n > 1e-6) {
        a.velocity = away * (0.4 / n);
      }
      a.facing = (view.robot.position - view.self.position).angle();
      if (view.t - phase_since_ > 1.5) {
        phase_ = PlayerPhase::kChasing;
        phase_since_ = view.t;
        next_pause_check_ = view.t + 1.0;
      }
      break;
    }
    case PlayerPhase::kChasing: {
      const double able_at =
          taken_at_ + view.avoid_s + parts_.periods_needed * handback_factor_ * view.evaluation_period_s;
      if (putting_back_) {
        // The robot gave up: no more play, the ball goes back.
        a = walk_to(view, robot_seen, parts_.walking_speed, hand_distance * 0.7);
        a.offer_hand = robot_distance <= hand_distance;
        break;
      }
      const bool able = view.t >= able_at;
      // The robot's first escape is watched, not chased: the first period's effort begins when it ends.
      const bool escaping = view.t < taken_at_ + view.avoid_s;
      if (!escaping) {
        start_effort_period(view);
      }
      if (going_) {
        effort_left_ -= walked;
      }
      if (view.t >= next_pause_check_) {
        next_pause_check_ = view.t + 1.0;
        if (rng_.chance(1.0 - parts_.persistence)) {
          pause_until_ = view.t + 1.0;
        }
      }
      if (view.t < pause_until_) {
        a.facing = (robot_seen - view.self.position).angle();
        break;
      }
      if (!able) {
        // Not yet up to it: moves about the robot at distances it cannot hand the ball over from, coming
        // nearer and falling back, from changing sides.
        if (view.t >= next_standoff_change_) {
          next_standoff_change_ = view.t + rng_.uniform(2.0, 5.0);
          standoff_ = hand_distance + rng_.uniform(0.3, 1.4);
          bearing_offset_ = rng_.uniform(-1.2, 1.2);
        }
        // People do not stand pressed against a wall or a table: the spot is kept clear of them.
        const core::Vec2 from_robot = view.self.position - robot_seen;
        const core::Vec2 target =
            clear_point(view, scene, robot_seen, from_robot.angle() + bearing_offset_, standoff_);
        a = walk_to(view, target, parts_.walking_speed, 0.1);
        a.facing = (robot_seen - view.self.position).angle();
        break;
      }
      // Sets off when the robot has stopped backing away and its gap fits the effort left; spent, they
      // wait for the next period (a robot that comes within reach still gets the ball).
      // A player without an effort limit (the schedule of section 4.4) goes at once, as scripted.
      const bool limited = parts_.effort_m < kUnlimitedEffortM;
      if (!going_ && (!limited || (!escaping && std::abs(receding) < kSettledSpeed && effort_left_ > 0.0 &&
                                   judged_gap(robot_distance, hand_distance, receding,
                                              parts_.reaction_time) <= effort_left_))) {
        going_ = true;
      }
      if (going_ && effort_left_ <= 0.0) {
        going_ = false;
      }
      if (!going_) {
        a = hold_distance(view, scene, robot_seen, std::max(robot_distance, hand_distance));
        a.offer_hand = robot_distance <= hand_distance;
        break;
      }
      if (parts_.sideways && !sideways_done_ && robot_distance < 1.6) {
        if (sideways_until_ <= view.t - 10.0 || sideways_until_ < phase_since_) {
          sideways_until_ = view.t + 3.0;
          sideways_sign_ = rng_.chance(0.5) ? 1.0 : -1.0;
        }
        if (view.t < sideways_until_) {
          const core::Vec2 to_robot = robot_seen - view.self.position;
          const double n = to_robot.norm();
          if (n > 1e-6) {
            const core::Vec2 side{-to_robot.y / n * sideways_sign_, to_robot.x / n * sideways_sign_};
            a.velocity = side * (0.8 * parts_.walking_speed);
            a.facing = to_robot.angle();
            stepping_sideways_ = true;
          }
          break;
        }
        sideways_done_ = true;
      }
      a = walk_to(view, robot_seen, parts_.walking_speed, hand_distance * 0.7);
      a.offer_hand = robot_distance <= hand_distance;
      break;
    }
  }
  return a;
}

}  // namespace robogame::sim
