#include "firmware/game/game.hpp"

#include <algorithm>
#include <cmath>

#include "firmware/core/angles.hpp"
#include "firmware/motion/envelope.hpp"

namespace robogame::game {

const char* to_string(State s) {
  switch (s) {
    case State::kRoam:
      return "roam";
    case State::kApproach:
      return "approach";
    case State::kAvoid:
      return "avoid";
    case State::kEvaluate:
      return "evaluate";
  }
  return "?";
}

const char* to_string(Result r) {
  switch (r) {
    case Result::kNone:
      return "none";
    case Result::kPositive:
      return "positive";
    case Result::kNegative:
      return "negative";
    case Result::kAbandoned:
      return "abandoned";
  }
  return "?";
}

const char* to_string(PsiRule r) {
  switch (r) {
    case PsiRule::kPaper:
      return "paper";
    case PsiRule::kSuccessBand:
      return "success_band";
    case PsiRule::kAdaptiveRate:
      return "adaptive_rate";
  }
  return "?";
}

const char* to_string(EventKind k) {
  switch (k) {
    case EventKind::kStateChanged:
      return "state_changed";
    case EventKind::kGameStarted:
      return "game_started";
    case EventKind::kPeriodEnded:
      return "period_ended";
    case EventKind::kGameEnded:
      return "game_ended";
    case EventKind::kCasesChanged:
      return "cases_changed";
    case EventKind::kUnexpectedSwitch:
      return "unexpected_switch";
    case EventKind::kCaseRefused:
      return "case_refused";
  }
  return "?";
}

Game::Game(const GameParams& params, const field::FieldParams& field, const motion::RoamParams& roam,
           cbr::CaseBase& cases)
    : params_(params),
      field_(field),
      roamer_(roam),
      cases_(cases),
      psi_(params.initial_psi),
      recent_success_(0.5F * (params.success_band_low + params.success_band_high)),
      success_step_(params.success_band_step),
      adaptive_rate_(params.adaptive_rate_max) {}

double Game::period_elapsed_s(core::TimePoint now) const {
  return state_ == State::kEvaluate ? core::to_seconds(core::age(now - held_for_, period_start_)) : 0.0;
}

core::TimePoint Game::advance_clock(const GameInputs& in) {
  // A held step's interval since the previous step counts as held: the clock stands on the held steps
  // and moves on again from the first step after the release.
  if (clock_started_ && in.held && in.now > last_step_) {
    held_for_ += in.now - last_step_;
  }
  if (!clock_started_ || in.now > last_step_) {
    last_step_ = in.now;
  }
  clock_started_ = true;
  return in.now - held_for_;
}

GameEvent Game::make(EventKind kind) const {
  GameEvent e;
  e.kind = kind;
  e.time = stamp_;
  e.from = state_;
  e.to = state_;
  e.game_id = game_id_;
  e.period = period_;
  e.player = player_;
  e.psi = psi_;
  e.mean_psi = static_cast<float>(cases_.mean_psi());
  return e;
}

void Game::push(core::IFixedVector<GameEvent>& events, GameEvent e) {
  if (!events.push_back(e)) {
    ++counters_.events_dropped;
  }
}

void Game::enter(State to, core::TimePoint now, core::IFixedVector<GameEvent>& events) {
  GameEvent e = make(EventKind::kStateChanged);
  e.to = to;
  push(events, e);
  ++counters_.transitions;
  state_ = to;
  state_since_ = now;
  if (to == State::kApproach) {
    lost_reference_ = now;
  }
  if (to == State::kRoam) {
    roam_restart_ = true;
  }
}

Game::Edge Game::update_cup(const GameInputs& in, core::TimePoint now) {
  if (!in.cup_valid) {
    return Edge::kNone;  // a stale or faulty switch says nothing; the accepted level is kept
  }
  if (!cup_known_) {
    cup_known_ = true;
    cup_level_ = in.ball_in_cup;
    cup_candidate_ = in.ball_in_cup;
    candidate_since_ = now;
    return Edge::kNone;
  }
  if (in.ball_in_cup != cup_candidate_) {
    if (cup_candidate_ != cup_level_) {
      ++counters_.bounces_filtered;  // the previous candidate did not last long enough
    }
    cup_candidate_ = in.ball_in_cup;
    candidate_since_ = now;
  }
  if (cup_candidate_ != cup_level_ &&
      core::age(now, candidate_since_) >= core::from_seconds(params_.cup_settle_s)) {
    cup_level_ = cup_candidate_;
    return cup_level_ ? Edge::kReturned : Edge::kPickedUp;
  }
  return Edge::kNone;
}

void Game::update_person(const GameInputs& in, core::TimePoint now) {
  if (in.person_present) {
    if (!person_seen_) {
      person_since_ = now;
    }
    person_seen_ = true;
    person_ever_ = true;
    person_last_ = now;
    person_last_odometry_ = in.odometry.transform(in.person.position);
  } else {
    person_seen_ = false;
  }
}

bool Game::person_lost(core::TimePoint now) const {
  // Measured from the last sighting, but never from before the approach or the game began, so that
  // a person seen long ago does not end a game at once; Avoid -> Evaluate does not restart the clock.
  const core::TimePoint since = person_ever_ ? std::max(person_last_, lost_reference_) : lost_reference_;
  return !person_seen_ && core::age(now, since) > core::from_seconds(params_.player_lost_timeout_s);
}

void Game::start_game(const GameInputs& in, core::TimePoint now, core::IFixedVector<GameEvent>& events) {
  game_id_ = next_game_id_++;
  lost_reference_ = now;
  player_ = in.player_id;
  if (player_ != success_of_) {
    success_of_ = player_;
    recent_success_ = 0.5F * (params_.success_band_low + params_.success_band_high);
    success_step_ = params_.success_band_step;
    recent_surprise_ = 0.0F;
    adaptive_rate_ = params_.adaptive_rate_max;
  }
  period_ = 0;
  escapes_this_game_ = 0;
  escape_until_ = now;
  refused_ = false;
  ++counters_.games_started;
  push(events, make(EventKind::kGameStarted));
  avoid_ends_game_ = false;
  enter(State::kAvoid, now, events);
}

void Game::start_period(core::TimePoint now) {
  ++period_;
  period_start_ = now;
  psi_ = params_.initial_psi;  // Algorithm I line 17
  current_case_ = 0;
  cases_.begin_period();
}

std::size_t Game::apply_period(cbr::Outcome outcome) {
  if (params_.psi_rule == PsiRule::kPaper) {
    return cases_.end_period(outcome, params_.learning_rate, stamp_);
  }
  const float won = outcome == cbr::Outcome::kPositive ? 1.0F : 0.0F;
  if (params_.psi_rule == PsiRule::kAdaptiveRate) {
    // psi_ is the PSI the robot played at when the period ended (the last case retrieved).
    recent_surprise_ += params_.recent_average_weight * ((won - psi_) - recent_surprise_);
    adaptive_rate_ = std::abs(recent_surprise_) > params_.adaptive_tolerance
                         ? std::min(adaptive_rate_ * params_.adaptive_grow, params_.adaptive_rate_max)
                         : std::max(adaptive_rate_ * params_.adaptive_shrink, params_.adaptive_rate_min);
    return cases_.end_period(outcome, static_cast<int>(std::lround(adaptive_rate_)), stamp_);
  }
  const float middle = 0.5F * (params_.success_band_low + params_.success_band_high);
  // This period counts at once, so that the step reacts to the result that is being applied.
  recent_success_ += params_.recent_average_weight * (won - recent_success_);
  const bool in_band =
      recent_success_ >= params_.success_band_low && recent_success_ <= params_.success_band_high;
  // Outside the band for long, the step grows geometrically so that PSI catches up with the player;
  // inside it decays back to the smallest step, so that a settled player's cases hardly move.
  success_step_ = in_band
                      ? std::max(success_step_ * params_.success_band_shrink, params_.success_band_step)
                      : std::min(success_step_ * params_.success_band_grow, params_.success_band_step_max);
  return cases_.end_period_shift(success_step_ * (won - middle), stamp_);
}

void Game::finish_period(cbr::Outcome outcome, core::IFixedVector<GameEvent>& events) {
  const std::size_t updated = apply_period(outcome);
  GameEvent e = make(EventKind::kPeriodEnded);
  e.result = outcome == cbr::Outcome::kPositive ? Result::kPositive : Result::kNegative;
  e.count = static_cast<std::uint32_t>(updated);
  push(events, e);
  if (outcome == cbr::Outcome::kPositive) {
    ++counters_.periods_positive;
  } else {
    ++counters_.periods_negative;
  }
  GameEvent c = make(EventKind::kCasesChanged);
  c.count = static_cast<std::uint32_t>(cases_.pending_changes());
  push(events, c);
}

void Game::end_game(Result result, core::TimePoint now, core::IFixedVector<GameEvent>& events) {
  GameEvent e = make(EventKind::kGameEnded);
  e.result = result;
  e.count = period_;
  push(events, e);
  switch (result) {
    case Result::kPositive:
      ++counters_.games_positive;
      break;
    case Result::kNegative:
      ++counters_.games_negative;
      break;
    default:
      ++counters_.games_abandoned;
      break;
  }
  rest_until_ = now + core::from_seconds(params_.rest_after_game_s);
}

void Game::unexpected(bool level, core::IFixedVector<GameEvent>& events) {
  ++counters_.unexpected_switch;
  GameEvent e = make(EventKind::kUnexpectedSwitch);
  e.ball_in_cup = level;
  push(events, e);
}

double Game::face(const GameInputs& in) const {
  if (!in.person_present) {
    return 0.0;
  }
  const double bearing = std::atan2(in.person.position.y, in.person.position.x);
  return std::clamp(params_.face_gain * bearing, -params_.max_face_rate, params_.max_face_rate);
}

core::Twist2 Game::look_for_person(const GameInputs& in) const {
  if (!person_ever_) {
    return {};
  }
  const core::Vec2 last = in.odometry.inverse_transform(person_last_odometry_);
  const double bearing = std::atan2(last.y, last.x);
  return {0.0, 0.0, std::clamp(params_.face_gain * bearing, -params_.max_face_rate, params_.max_face_rate)};
}

core::Twist2 Game::keep_motion_in_view(core::Twist2 t, const GameInputs& in) const {
  const double speed = std::hypot(t.vx, t.vy);
  // A motion the envelope refuses does not happen: turning to see where it would go only turns the robot
  // from the player (who is then lost behind it), so it keeps facing them. An escape is seen where it goes.
  if (params_.motion_view_rad <= 0.0 || speed < 0.05 || (in.motion_refused && !escaping_)) {
    return t;
  }
  const double angle = std::atan2(t.vy, t.vx);
  const double beyond = std::abs(angle) - params_.motion_view_rad;
  if (beyond > 0.0) {
    t.omega = std::copysign(std::min(params_.face_gain * beyond + 0.3, params_.max_face_rate), angle);
  }
  return t;
}

core::Twist2 Game::roam(const GameInputs& in, core::TimePoint now) {
  if (roam_restart_) {
    roamer_.restart(in.odometry, now);
    roam_restart_ = false;
  }
  return roamer_.step(in.odometry, in.obstacles, in.swept_radius, now);
}

core::Twist2 Game::approach(const GameInputs& in) const {
  if (!in.person_present) {
    return look_for_person(in);
  }
  const core::Pose2& p = in.person;
  // The robot seen from the person: in front of them, go straight to the waiting point; beside or behind,
  // first to a point at their side so as not to cut through them.
  const core::Vec2 robot_in_person = p.inverse_transform({0.0, 0.0});
  core::Vec2 target_in_person{params_.approach_distance_m, 0.0};
  if (robot_in_person.x < 0.2) {
    const double side = robot_in_person.y >= 0.0 ? 1.0 : -1.0;
    target_in_person = {0.3, side * params_.detour_radius_m};
  } else if (p.position.norm() < params_.approach_distance_m) {
    // In front of the person and nearer than the waiting point: they came to take the ball. The robot
    // waits facing them; backing off to the waiting point would move it where the laser does not look
    // and turn the cup away from the hand that reaches for it.
    return {0.0, 0.0, face(in)};
  }
  const core::Vec2 target = p.transform(target_in_person);
  core::Vec2 v = target * params_.approach_gain;
  const double speed = v.norm();
  if (speed > params_.approach_speed) {
    v *= params_.approach_speed / speed;
  }
  return {v.x, v.y, face(in)};
}

core::Twist2 Game::avoid(const GameInputs& in) const {
  if (!in.person_present || in.person.position.norm() < 1e-6) {
    return {-params_.avoid_speed, 0.0, 0.0};  // straight back, away from where the person was
  }
  const core::Vec2 away = -in.person.position / in.person.position.norm();
  return {away.x * params_.avoid_speed, away.y * params_.avoid_speed, face(in)};
}

bool Game::stuck(const GameInputs& in, core::TimePoint now) {
  if (!in.motion_refused || now < escape_until_) {
    refused_ = false;  // moving, or escaping: an escape refused in turn counts from its end
    return false;
  }
  if (!refused_) {
    refused_ = true;
    refused_since_ = now;
  }
  return params_.stuck_escape_s > 0.0 &&
         core::age(now, refused_since_) >= core::from_seconds(params_.stuck_escape_s);
}

bool Game::start_escape(const GameInputs& in, core::TimePoint now) {
  // Sixteen directions; each scored by its free distance (up to kEnough: farther says nothing more), those
  // with a part towards the player left out: the retreat the field wanted must not turn into an approach.
  constexpr int kDirections = 16;
  constexpr double kEnough = 1.5;
  constexpr double kMinFree = 0.4;  // beyond the envelope's stop distance with room to brake
  const core::Vec2 to_player = in.person_present && in.person.position.norm() > 1e-6
                                   ? in.person.position / in.person.position.norm()
                                   : core::Vec2{};
  double best_free = 0.0;
  core::Vec2 best;
  for (int i = 0; i < kDirections; ++i) {
    const core::Vec2 dir = core::unit_vector(core::kTwoPi * i / kDirections);
    if (dir.dot(to_player) > 1e-9) {
      continue;
    }
    // Ties go to the direction farthest from the player.
    const double free = std::min(motion::free_distance(in.obstacles, dir, in.swept_radius), kEnough) -
                        0.01 * dir.dot(to_player);
    if (free > best_free) {
      best_free = free;
      best = dir;
    }
  }
  refused_ = false;  // the next attempt waits stuck_escape_s again
  ++escapes_this_game_;
  if (best_free < kMinFree) {
    return false;
  }
  escape_direction_ = core::rotate(best, in.odometry.heading);
  escape_until_ = now + core::from_seconds(params_.escape_duration_s);
  ++counters_.escapes;
  return true;
}

core::Twist2 Game::evaluate(const GameInputs& in, core::IFixedVector<GameEvent>& events) {
  if (!in.person_present) {
    return look_for_person(in);
  }
  cbr::Observation obs;
  obs.player = player_;
  obs.x = static_cast<float>(in.person.position.x);
  obs.y = static_cast<float>(in.person.position.y);
  obs.heading = static_cast<float>(in.person.heading);
  const float psi_for_new = params_.new_case_takes_current_psi ? psi_ : params_.initial_psi;
  const cbr::Match m = cases_.observe(obs, psi_for_new, stamp_);
  if (m.ok) {
    psi_ = m.psi;
    current_case_ = m.id;
  } else {
    ++counters_.cases_refused;
    push(events, make(EventKind::kCaseRefused));
  }
  // The field is evaluated at the robot (the origin of the robot frame) around the person's pose.
  const field::GaussianSet set = field::interpolate(field_, static_cast<double>(psi_));
  const core::Vec2 v = field::velocity(field_, set, in.person, {0.0, 0.0});
  if (escaping_) {
    const core::Vec2 dir = core::rotate(escape_direction_, -in.odometry.heading);
    return {dir.x * params_.escape_speed, dir.y * params_.escape_speed, face(in)};
  }
  return {v.x, v.y, face(in)};
}

core::Twist2 Game::step(const GameInputs& in, core::IFixedVector<GameEvent>& events) {
  stamp_ = in.now;
  const core::TimePoint now = advance_clock(in);
  if (in.held) {
    return {};  // standing still, timers stopped: the cup and the person are looked at again on release
  }
  const Edge edge = update_cup(in, now);
  update_person(in, now);
  const core::Duration in_state = core::age(now, state_since_);

  switch (state_) {
    case State::kRoam: {
      if (edge == Edge::kPickedUp) {
        // Someone took the ball while the robot roamed: a game if a person is there, else a surprise.
        if (in.person_present) {
          start_game(in, now, events);
        } else {
          unexpected(false, events);
        }
        break;
      }
      const bool confirmed = person_seen_ &&
                             core::age(now, person_since_) >= core::from_seconds(params_.person_confirm_s) &&
                             in.person.position.norm() <= params_.max_start_range_m;
      if (cup_known_ && cup_level_ && confirmed && now >= rest_until_) {
        enter(State::kApproach, now, events);
      }
      break;
    }
    case State::kApproach:
      if (edge == Edge::kPickedUp) {
        start_game(in, now, events);
      } else if (edge == Edge::kReturned) {
        unexpected(true, events);
      } else if (person_lost(now)) {
        enter(State::kRoam, now, events);
      } else if (params_.approach_timeout_s > 0.0 &&
                 in_state >= core::from_seconds(params_.approach_timeout_s)) {
        // Not taken: rest before inviting anyone again (the controller passes this person over meanwhile).
        rest_until_ = now + core::from_seconds(params_.rest_after_game_s);
        enter(State::kRoam, now, events);
      }
      break;
    case State::kAvoid:
      if (!avoid_ends_game_) {
        if (edge == Edge::kReturned) {
          // Handed back before Evaluate began: a Positive game with no visited case.
          finish_period(cbr::Outcome::kPositive, events);
          end_game(Result::kPositive, now, events);
          avoid_ends_game_ = true;
          enter(State::kAvoid, now, events);
        } else if (edge == Edge::kPickedUp) {
          unexpected(false, events);
        } else if (person_lost(now) || in.player_id != player_) {
          // Lost, or the operator named another player: this game's cases would be filed wrongly.
          cases_.discard_period();
          end_game(Result::kAbandoned, now, events);
          enter(State::kRoam, now, events);
        } else if (in_state >= core::from_seconds(params_.avoid_duration_s)) {
          start_period(now);
          enter(State::kEvaluate, now, events);
        }
      } else {
        if (edge == Edge::kPickedUp) {
          // Taken again right after handing it back: the player wants another game.
          if (in.person_present) {
            start_game(in, now, events);
          } else {
            unexpected(false, events);
          }
        } else if (edge == Edge::kReturned) {
          unexpected(true, events);
        } else if (in_state >= core::from_seconds(params_.avoid_duration_s)) {
          avoid_ends_game_ = false;
          enter(State::kRoam, now, events);
        }
      }
      break;
    case State::kEvaluate:
      if (edge == Edge::kReturned) {
        finish_period(cbr::Outcome::kPositive, events);
        end_game(Result::kPositive, now, events);
        avoid_ends_game_ = true;
        enter(State::kAvoid, now, events);
      } else if (edge == Edge::kPickedUp) {
        unexpected(false, events);
      } else if (person_lost(now) || in.player_id != player_) {
        cases_.discard_period();
        end_game(Result::kAbandoned, now, events);
        enter(State::kRoam, now, events);
      } else if (core::age(now, period_start_) >= core::from_seconds(params_.evaluation_period_s)) {
        finish_period(cbr::Outcome::kNegative, events);
        if (params_.max_periods_per_game != 0 && period_ >= params_.max_periods_per_game) {
          end_game(Result::kNegative, now, events);
          enter(State::kRoam, now, events);
        } else {
          start_period(now);  // Algorithm I: Negative, update, and the next Evaluate begins
        }
      } else if (stuck(in, now)) {
        if (escapes_this_game_ >= params_.max_escapes_per_game) {
          // Stuck with no escape left: the game cannot go on here; nothing is learnt from this period.
          ++counters_.games_ended_stuck;
          cases_.discard_period();
          end_game(Result::kAbandoned, now, events);
          enter(State::kRoam, now, events);
        } else {
          (void)start_escape(in, now);  // with no direction free the robot stands, and tries again later
        }
      }
      escaping_ = state_ == State::kEvaluate && now < escape_until_;
      break;
  }

  switch (state_) {
    case State::kRoam:
      return roam(in, now);
    // Every state that moves by the person keeps its motion where the laser sees: the approach's detour
    // and the field's retreat go backwards as often as Avoid does.
    case State::kApproach:
      return keep_motion_in_view(approach(in), in);
    case State::kAvoid:
      return keep_motion_in_view(avoid(in), in);
    case State::kEvaluate:
      return keep_motion_in_view(evaluate(in, events), in);
  }
  return {};
}

}  // namespace robogame::game
