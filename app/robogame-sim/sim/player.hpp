#pragma once
// Simulated players. A player's skill is made of parts: how fast they walk, how late they react to the
// robot's moves, how far they reach, how persistently they chase (attention), how much walking the ball
// is worth to them in one evaluation period (effort), how long they take at the cup to pick the ball up,
// and, for scripted players, how long into a game they need before they are up to handing it back.
// The challenge the robot sets is what decides a period: the player sets off after the robot only while
// its gap (the distance beyond the player's reach, plus how far it recedes in one reaction time) fits the
// effort left in this period, and every metre walked after it (a robot that backs away costs more, as do
// the pauses in which it regains its distance) uses the effort up; a player whose effort runs out waits
// for the next period. The effort is drawn anew for every period from a log-normal distribution (a median
// and a spread), so a skilled player sometimes fails a period and an unskilled one sometimes wins it
// against a far robot. The scripted hand-back time (a median in periods and a spread, drawn per game) is
// what the paper's own simulation used (section 4.4, the schedule preset); the other presets need none.
// Presets: unskilled, skilled, improving and declining (skill moving between the two over the session),
// sideways (a skilled player who circles the robot before closing in, section 5.3), the learning-rate
// schedule of section 4.4 (10 games needing 4 periods, then 40 needing 1, no spread, no effort limit) and
// waiting (a skilled player who stands still where they are until the robot comes and offers the ball).

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <string_view>

#include "app/robogame-sim/world/random.hpp"
#include "app/robogame-sim/world/scene.hpp"
#include "firmware/core/pose2.hpp"

namespace robogame::sim {

// An effort no chase in a room can use up (the scripted players of section 4.4 and the world's tests).
inline constexpr double kUnlimitedEffortM = 1000.0;

struct SkillParts {
  double walking_speed = 0.7;  // m/s while chasing
  double reaction_time = 0.5;  // s: the player steers towards where the robot was this long ago
  double reach_m = 0.45;       // from the body's centre to the cup beyond the robot's rim
  double persistence = 0.8;    // 0..1: share of time spent chasing (the rest in short pauses)
  // The walking the ball is worth to the player in one evaluation period: the median in metres and the
  // standard deviation of its logarithm (each period draws its own). kUnlimitedEffortM: no limit.
  double effort_m = kUnlimitedEffortM;
  double effort_spread = 0.0;
  // The median time, in evaluation periods after the robot's first escape, before the player is up to
  // handing the ball back, and the standard deviation of its logarithm (each game draws its own time).
  double periods_needed = 2.0;
  double handback_spread = 0.0;
  double pickup_s = 0.0;  // mean time at the cup before the ball comes out (each take: 0.5 to 1.5 times it)
  bool sideways = false;  // circles the robot sideways before closing in
  // Stands motionless where they are (legs side by side, a sway of 1 cm) until the robot has offered the
  // ball within 1.6 m for 1 s; not drawn to a robot that stands elsewhere.
  bool waits = false;
};

// The two ends of the skill scale and a point between them (skill in [0, 1], each part linear; the effort
// and the hand-back time on the log scale).
SkillParts unskilled_parts();
SkillParts skilled_parts();
SkillParts parts_at(double skill);
// Skilled, but waiting for the robot (SkillParts::waits).
SkillParts waiting_parts();

// A random place in the scene where a person would stand and wait: at least 0.7 m from walls, furniture
// and legs (not pressed to a wall, not among a table's legs, not inside a cupboard) and at least
// `min_distance_m` from `away_from` (the robot's start, so that the robot has to find them), facing a
// random way. Deterministic for a seed; the room's centre when 200 draws find no such place.
core::Pose2 random_waiting_pose(const Scene& scene, core::Vec2 away_from, double min_distance_m,
                                std::uint64_t seed);

enum class PlayerPreset : std::uint8_t {
  kUnskilled,
  kSkilled,
  kImproving,
  kDeclining,
  kSideways,
  kSchedule,
  kWaiting
};

// Parses "unskilled", "skilled", "improving", "declining", "sideways", "schedule", "waiting". Returns
// nullopt otherwise.
std::optional<PlayerPreset> parse_preset(std::string_view name);
std::string_view preset_name(PlayerPreset p);
// The skill parts of game `game` (0-based) of a session of `games` games. Returns them; never fails.
SkillParts parts_for_game(PlayerPreset preset, int game, int games);

// What the player can see of the world on one tick.
struct PlayerView {
  double t = 0.0;     // s since the start of the run
  core::Pose2 self;   // the person's pose, world frame
  core::Pose2 robot;  // the robot's true pose
  double robot_radius = 0.23;
  bool holding_ball = false;
  double evaluation_period_s = 20.0;  // the game's evaluation period (the scripted skill part counts these)
  double avoid_s = 3.0;               // the robot's first escape after the ball is taken
  double keep_clear_m = 0.45;         // body centre to walls and furniture where the player chooses to stand
  bool robot_offers = false;          // the robot faces the player and does not turn away (it invites)
  bool robot_still = false;           // the robot stands (it waits, for someone or for nothing)
};

// What the player does on one tick.
struct PlayerAction {
  core::Vec2 velocity;      // desired, world frame
  double facing = 0.0;      // desired body heading, world frame
  bool offer_hand = false;  // reaching for the cup: takes the ball when it is there, returns it when held
};

enum class PlayerPhase : std::uint8_t { kWandering, kTaking, kRetreating, kChasing, kLeaving };
std::string_view phase_name(PlayerPhase p);

class PlayerModel {
 public:
  PlayerModel(const SkillParts& parts, std::uint64_t seed);

  // Sets the parts for the next game (the session changes them between games). Never fails.
  void set_parts(const SkillParts& parts) { parts_ = parts; }
  const SkillParts& parts() const { return parts_; }

  // Decides this tick's action. `ball_taken` / `ball_returned` tell it that the hand-over just happened.
  // Returns the action; never fails.
  PlayerAction decide(const PlayerView& view, const Scene& scene, double dt);
  void on_ball_taken(double t);
  void on_ball_returned(double t);
  // The robot gave the game up while the player holds the ball: the player goes straight to put it back.
  void on_game_given_up(double t);

  PlayerPhase phase() const { return phase_; }
  double reach() const { return parts_.reach_m; }
  // True while the last decision was a sideways step around the robot (the sideways preset, section 5.3).
  bool stepping_sideways() const { return stepping_sideways_; }
  // This game's drawn time before the player can hand the ball back, in evaluation periods.
  double periods_needed_this_game() const { return parts_.periods_needed * handback_factor_; }
  // The walking left of this period's effort (m; the draw itself until the player sets off), and whether
  // the player is after the robot now. Both refer to the current game's current period.
  double effort_left() const { return effort_left_; }
  bool going_for_robot() const { return going_; }
  // The gap the player judges before setting off: the seen robot's distance beyond reach, plus how far it
  // recedes in one reaction time. Returns metres, 0 when the robot is within reach.
  static double judged_gap(double robot_distance, double hand_distance, double receding_speed,
                           double reaction_time);

 private:
  core::Vec2 delayed_robot(const PlayerView& view);
  // Standing still at the spot where waiting began (SkillParts::waits).
  PlayerAction wait_in_place(const PlayerView& view);
  core::Vec2 random_point(const Scene& scene);
  // A point `distance` from `centre` at `bearing` or the nearest bearing to it whose surroundings are clear
  // by view.keep_clear_m; the wanted point when no bearing is clear.
  core::Vec2 clear_point(const PlayerView& view, const Scene& scene, core::Vec2 centre, double bearing,
                         double distance) const;
  PlayerAction walk_to(const PlayerView& view, core::Vec2 target, double speed, double stop_distance) const;
  // Keeping one's distance from the robot, facing it, with slow steps round it from side to side.
  PlayerAction hold_distance(const PlayerView& view, const Scene& scene, core::Vec2 robot_seen,
                             double distance);
  // A new effort at the start of each evaluation period of the game (timed from the take, as the player
  // sees the robot's escape and its periods). Returns true when a new period began on this tick.
  bool start_effort_period(const PlayerView& view);

  SkillParts parts_;
  Rng rng_;
  PlayerPhase phase_ = PlayerPhase::kWandering;
  core::Vec2 waypoint_;
  bool have_waypoint_ = false;
  double taken_at_ = 0.0;
  double handback_factor_ = 1.0;  // this game's draw: the time needed is periods_needed times this
  int effort_period_ = -1;        // the game's period the effort was drawn for (-1: none yet)
  double effort_left_ = kUnlimitedEffortM;
  bool going_ = false;  // set off after the robot in this period
  core::Vec2 last_self_;
  core::Vec2 last_robot_;
  bool have_last_ = false;
  double pickup_wait_ = 0.0;    // this take's time at the cup
  double at_cup_since_ = -1.0;  // since when the player has stood within reach of the cup
  double phase_since_ = 0.0;
  double offered_last_ = 0.0;        // when the robot last offered the ball while the player went to take it
  double robot_still_since_ = -1.0;  // since when the robot has stood within reach of curiosity
  double pause_until_ = 0.0;
  double next_pause_check_ = 0.0;
  double sideways_until_ = 0.0;
  double sideways_sign_ = 1.0;
  bool sideways_done_ = false;
  bool stepping_sideways_ = false;
  bool putting_back_ = false;
  double next_standoff_change_ = 0.0;
  double standoff_ = 1.0;
  double bearing_offset_ = 0.0;
  core::Pose2 waiting_at_;  // where the waiting player stands, set when waiting begins
  bool waiting_ = false;
  double offered_since_ = -1.0;  // since when the robot has offered the ball to the waiting player
  std::deque<std::pair<double, core::Vec2>> robot_history_;
  // Wandering or leaving: a waypoint the player makes no headway towards (less than kProgressM in
  // kHeldUpS) is given up for another.
  static constexpr double kProgressM = 0.1;
  static constexpr double kHeldUpS = 4.0;
  core::Vec2 progress_from_;
  double progress_since_ = 0.0;
};

}  // namespace robogame::sim
