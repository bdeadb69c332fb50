#pragma once
// The adaptive game of the paper's Algorithm I as a state machine stepped once per tick:
//   Roam -> Approach -> (ball picked up) Avoid -> Evaluate -> ... -> (ball returned) Avoid -> Roam.
// Evaluate runs evaluation periods: PSI starts at initial_psi, every tick the robot moves by the field
// for the current PSI and PSI is taken from the case base; ball returned: Positive, period expired:
// Negative and a new period starts; each period's result updates the visited cases. The player lost for
// longer than a timeout ends the game (Abandoned, nothing learnt) and the robot roams again.
// While the operator holds the game (GameInputs::held) it stands still: no transition, no event, and its
// clock stops, so no period, Avoid, player-lost, confirmation, settle or rest time runs out meanwhile.
// Pure and deterministic: time, person, cup and obstacles are inputs; randomness is the seeded roamer.

#include <cstdint>
#include <span>

#include "firmware/cbr/case_base.hpp"
#include "firmware/core/fixed_vector.hpp"
#include "firmware/core/pose2.hpp"
#include "firmware/core/time.hpp"
#include "firmware/field/potential_field.hpp"
#include "firmware/motion/roam.hpp"

namespace robogame::game {

enum class State : std::uint8_t { kRoam, kApproach, kAvoid, kEvaluate };
enum class Result : std::uint8_t { kNone, kPositive, kNegative, kAbandoned };

const char* to_string(State s);
const char* to_string(Result r);

enum class EventKind : std::uint8_t {
  kStateChanged,      // from -> to
  kGameStarted,       // ball picked up: game_id, player
  kPeriodEnded,       // result Positive/Negative, period, count = cases updated
  kGameEnded,         // result, count = periods played
  kCasesChanged,      // count = changes pending in the case base (the store drains them)
  kUnexpectedSwitch,  // a cup edge that makes no sense in this state: ball_in_cup = the new level
  kCaseRefused,       // the case base was full and nothing could be evicted (PSI kept)
};
const char* to_string(EventKind k);

struct GameEvent {
  EventKind kind = EventKind::kStateChanged;
  core::TimePoint time{};
  State from = State::kRoam;
  State to = State::kRoam;
  Result result = Result::kNone;
  std::uint32_t game_id = 0;
  std::uint32_t period = 0;  // 1-based within the game
  cbr::PlayerId player = 0;
  float psi = 0.5F;       // the current PSI
  float mean_psi = 0.5F;  // over the whole case base
  std::uint32_t count = 0;
  bool ball_in_cup = false;
};

// Enough for the worst tick (period end + game end + two state changes + case notice + unexpected).
inline constexpr std::size_t kMaxEventsPerTick = 12;
using EventList = core::FixedVector<GameEvent, kMaxEventsPerTick>;

// How a period's result changes the visited cases' PSI (docs/game.md).
//   kPaper: psi <- psi + (L/100)(T - psi) (facts.md section 1): PSI settles near the share of periods won.
//   kSuccessBand: psi <- psi + step (T - c), c the middle of [success_band_low, success_band_high]: a won
//     period raises PSI (the robot keeps farther away, the game gets harder) and a lost one lowers it, so
//     PSI settles where the player wins a share c of the periods. The step is the player's own: it grows by
//     success_band_grow each period the player's recent success rate (a moving average over their periods)
//     stays outside the band, up to success_band_step_max, so that PSI follows a change of skill, and
//     shrinks by success_band_shrink each period inside it, down to success_band_step, so that PSI holds
//     steady once the challenge fits. L is not used by this rule.
//   kAdaptiveRate: the paper's update with the player's own learning rate instead of L: it grows by
//     adaptive_grow each period the player's recent surprise (a moving average of T - PSI, PSI the value the
//     robot played at) exceeds adaptive_tolerance, up to adaptive_rate_max, so that PSI catches up with a
//     change of skill, and shrinks by adaptive_shrink each other period, down to adaptive_rate_min, so that
//     the cases of a steady player fluctuate little. PSI still estimates the share of periods won.
enum class PsiRule : std::uint8_t { kPaper, kSuccessBand, kAdaptiveRate };
const char* to_string(PsiRule r);

struct GameParams {
  double avoid_duration_s = 3.0;           // paper: backs away fast for 3 s
  double avoid_speed = 0.6;                // m/s desired (the envelope slows it near the person)
  double evaluation_period_s = 20.0;       // ours: long enough for a slow player to reach the robot
  float initial_psi = 0.5F;                // paper: PSI = 0.5 at the start of Evaluate
  int learning_rate = 40;                  // L in 0..100; paper uses 40
  bool new_case_takes_current_psi = true;  // else new cases start at initial_psi
  double player_lost_timeout_s = 5.0;      // no player for this long ends the game
  double person_confirm_s = 0.5;           // a person must be seen this long before Roam approaches
  double max_start_range_m = 4.0;          // persons farther than this are not approached
  double cup_settle_s = 0.1;               // a new cup level counts after being stable this long (bounce)
  double approach_distance_m = 0.7;        // where the robot waits in front of the person, within reach
  double approach_speed = 0.4;             // m/s
  double approach_gain = 1.0;              // (m/s) per m of distance to the approach point
  double detour_radius_m = 1.0;            // side waypoint when the robot is behind the person
  double rest_after_game_s = 10.0;         // Roam ignores people this long after a game
  // An offer not taken for this long is given up (back to Roam; the controller then passes the person
  // over, and the game rests rest_after_game_s): a bystander does not hold the robot for ever. 0 = wait
  // for ever.
  double approach_timeout_s = 120.0;
  double face_gain = 2.0;  // rad/s per rad: the robot turns to face the person
  // Moving more than this from ahead (the laser sees 2.09 rad to each side), the robot turns towards its
  // motion instead of facing the person, so that it sees where it goes (backing away from a person
  // straight behind it is blind: walls and people there are not seen). 0 = always face the person.
  double motion_view_rad = 1.6;
  double max_face_rate = 1.2;  // rad/s
  // Evaluate whose wanted motion the envelope has refused (GameInputs::motion_refused) for stuck_escape_s
  // (an obstacle the field pushes the robot against, which the field itself does not know of): the robot
  // moves for escape_duration_s at escape_speed in the freest direction that does not close in on the
  // player; with no direction free it stands and tries again after another stuck_escape_s. Stuck once more
  // after max_escapes_per_game such attempts in one game, the game ends Abandoned (nothing learnt from the
  // period) and the robot roams: it never stands for ever where the field cannot move it (a player who
  // can hand the ball back catches a robot that stands meanwhile). stuck_escape_s = 0: never.
  double stuck_escape_s = 4.0;
  double escape_duration_s = 2.0;
  double escape_speed = 0.3;  // m/s
  std::uint32_t max_escapes_per_game = 5;
  std::uint32_t max_periods_per_game = 0;  // 0 = unlimited (the paper's loop); else Negative ends the game
  PsiRule psi_rule = PsiRule::kPaper;
  float success_band_low = 0.4F;       // kSuccessBand: the wanted share of periods won, low end
  float success_band_high = 0.8F;      // and high end
  float success_band_step = 0.05F;     // PSI moved per period by step (T - band middle): the smallest step
  float success_band_step_max = 0.1F;  // the largest step, reached outside the band
  float success_band_grow = 2.0F;      // the step's factor per period outside the band (>= 1)
  float success_band_shrink = 0.5F;    // and inside it (<= 1)
  // kAdaptiveRate: the learning rate's range (percent, like L), its factors and the surprise that grows it.
  float adaptive_rate_min = 15.0F;
  float adaptive_rate_max = 60.0F;
  float adaptive_grow = 2.0F;
  float adaptive_shrink = 0.7F;
  float adaptive_tolerance = 0.35F;
  // Both rules' moving averages of the player's recent periods: this weight per period (about 1/weight
  // periods' memory).
  float recent_average_weight = 0.2F;
};

struct GameInputs {
  core::TimePoint now{};
  // The player, if a fresh confirmed one exists: position and heading relative to the robot (robot frame).
  bool person_present = false;
  core::Pose2 person;
  cbr::PlayerId player_id = 0;
  // The cup: level is only used while valid (fresh, no fault).
  bool cup_valid = false;
  bool ball_in_cup = false;
  // For roaming: odometry pose and obstacle points (robot frame), and the robot's swept radius.
  core::Pose2 odometry;
  std::span<const core::Vec2> obstacles;
  double swept_radius = 0.28;
  // The envelope refused the motion the game wanted on the previous tick (cut it to nearly nothing): the
  // controller tells, since only it shapes the command.
  bool motion_refused = false;
  // The operator holds the game: step() returns zero, changes nothing and the game's clock stops. The
  // other inputs are not looked at; on release the game goes on from where it stood.
  bool held = false;
};

struct GameCounters {
  std::uint64_t games_started = 0;
  std::uint64_t games_positive = 0;
  std::uint64_t games_negative = 0;  // ended after max_periods_per_game Negative periods
  std::uint64_t games_abandoned = 0;
  std::uint64_t periods_positive = 0;
  std::uint64_t periods_negative = 0;
  std::uint64_t transitions = 0;
  std::uint64_t unexpected_switch = 0;
  std::uint64_t bounces_filtered = 0;
  std::uint64_t cases_refused = 0;
  std::uint64_t events_dropped = 0;
  std::uint64_t escapes = 0;            // Evaluate moved off in a free direction after being stuck
  std::uint64_t games_ended_stuck = 0;  // of games_abandoned: stuck with no escape left
};

class Game {
 public:
  Game(const GameParams& params, const field::FieldParams& field, const motion::RoamParams& roam,
       cbr::CaseBase& cases);

  // One tick: advances the state machine, appends this tick's events to `events` (a full list drops the
  // rest, counted) and returns the desired body velocity (robot frame) before limits and envelope.
  // A held step (in.held) returns zero and only stops the game's clock. Never fails.
  core::Twist2 step(const GameInputs& in, core::IFixedVector<GameEvent>& events);

  State state() const { return state_; }
  bool avoid_ends_game() const { return avoid_ends_game_; }  // Avoid after the ball came back
  float psi() const { return psi_; }
  std::uint32_t game_id() const { return game_id_; }
  std::uint32_t period() const { return period_; }
  // Evaluate: the seconds of the period so far on the game's clock (held time left out), as of `now`,
  // the time of the latest step or later; 0 in the other states.
  double period_elapsed_s(core::TimePoint now) const;
  bool ball_in_cup() const { return cup_level_; }
  cbr::CaseId current_case() const { return current_case_; }
  const GameCounters& counters() const { return counters_; }
  const GameParams& params() const { return params_; }
  // The current player's recent share of periods won (a moving average, kSuccessBand's input); starts at
  // the band's middle for every new player.
  float recent_success() const { return recent_success_; }
  // kSuccessBand's step for the current player's next period: success_band_step for every new player.
  float success_step() const { return success_step_; }
  // kAdaptiveRate: the current player's moving average of T - PSI, and their learning rate (percent; a new
  // player starts at adaptive_rate_max: nothing is known of them yet).
  float recent_surprise() const { return recent_surprise_; }
  float adaptive_rate() const { return adaptive_rate_; }
  // Game ids continue from here (the store sets it from its history at start-up).
  void set_next_game_id(std::uint32_t id) { next_game_id_ = id; }

 private:
  enum class Edge : std::uint8_t { kNone, kPickedUp, kReturned };

  Edge update_cup(const GameInputs& in, core::TimePoint now);
  void update_person(const GameInputs& in, core::TimePoint now);
  bool person_lost(core::TimePoint now) const;
  void enter(State to, core::TimePoint now, core::IFixedVector<GameEvent>& events);
  void push(core::IFixedVector<GameEvent>& events, GameEvent e);
  GameEvent make(EventKind kind) const;
  void start_game(const GameInputs& in, core::TimePoint now, core::IFixedVector<GameEvent>& events);
  void start_period(core::TimePoint now);
  // Applies the period's result to the visited cases by params_.psi_rule. Returns how many were updated.
  std::size_t apply_period(cbr::Outcome outcome);
  void finish_period(cbr::Outcome outcome, core::IFixedVector<GameEvent>& events);
  void end_game(Result result, core::TimePoint now, core::IFixedVector<GameEvent>& events);
  void unexpected(bool level, core::IFixedVector<GameEvent>& events);
  // Advances the held time by this step's share and returns the game's clock at in.now.
  core::TimePoint advance_clock(const GameInputs& in);

  core::Twist2 roam(const GameInputs& in, core::TimePoint now);
  core::Twist2 approach(const GameInputs& in) const;
  core::Twist2 avoid(const GameInputs& in) const;
  core::Twist2 evaluate(const GameInputs& in, core::IFixedVector<GameEvent>& events);
  double face(const GameInputs& in) const;
  // No person this tick: a turn in place towards where the player was last seen, so that someone who
  // left the laser's view at its edge or behind is looked for before the lost timeout ends the game.
  core::Twist2 look_for_person(const GameInputs& in) const;
  // Evaluate: whether the wanted motion has been refused for stuck_escape_s.
  bool stuck(const GameInputs& in, core::TimePoint now);
  // An attempt to escape: starts one in the freest direction that does not close in on the player. Returns
  // false when no direction is free (the attempt counts; the robot stands).
  bool start_escape(const GameInputs& in, core::TimePoint now);
  // The twist with its turn replaced, when it moves beyond motion_view_rad, by a turn towards the motion;
  // unchanged while the envelope refuses the motion (in.motion_refused), outside an escape.
  core::Twist2 keep_motion_in_view(core::Twist2 t, const GameInputs& in) const;

  GameParams params_;
  field::FieldParams field_;
  motion::Roamer roamer_;
  cbr::CaseBase& cases_;

  // Two times: events and case updates are stamped with the host's time of the step (stamp_: the store
  // turns it into wall time), while every timer below runs on the game's clock, the host's time less the
  // time spent held (held_for_), so that a hold stops them all at once. The private functions' `now` is
  // that clock.
  core::TimePoint stamp_{};
  core::TimePoint last_step_{};
  core::Duration held_for_{0};
  bool clock_started_ = false;

  State state_ = State::kRoam;
  bool avoid_ends_game_ = false;
  bool roam_restart_ = true;
  core::TimePoint state_since_{};
  core::TimePoint period_start_{};
  core::TimePoint rest_until_{};
  float psi_;
  std::uint32_t game_id_ = 0;
  std::uint32_t next_game_id_ = 1;
  std::uint32_t period_ = 0;
  cbr::PlayerId player_ = 0;
  cbr::CaseId current_case_ = 0;
  cbr::PlayerId success_of_ = 0;  // whose periods recent_success_ averages
  float recent_success_ = 0.6F;
  float success_step_ = 0.1F;  // kSuccessBand's step, grown and shrunk per period (see PsiRule)
  float recent_surprise_ = 0.0F;
  float adaptive_rate_ = 60.0F;

  bool cup_known_ = false;
  bool cup_level_ = false;
  bool cup_candidate_ = false;
  core::TimePoint candidate_since_{};

  bool person_seen_ = false;
  core::TimePoint person_since_{};
  core::TimePoint person_last_{};
  core::Vec2 person_last_odometry_;  // where the person was last seen, odometry frame
  core::TimePoint lost_reference_{};
  bool person_ever_ = false;

  bool refused_ = false;  // the wanted motion is being refused, since refused_since_
  core::TimePoint refused_since_{};
  core::TimePoint escape_until_{};
  core::Vec2 escape_direction_;  // unit, odometry frame, so that it stays put while the robot turns
  std::uint32_t escapes_this_game_ = 0;
  bool escaping_ = false;  // this tick's Evaluate motion is the escape

  GameCounters counters_;
};

}  // namespace robogame::game
