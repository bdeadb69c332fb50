#pragma once
// The robot's face: the head's 16 x 8 LED matrix shows an expression chosen from the game's situation.
// Situation (fixed here: what the game can be doing) -> expression (named in the face file, config/face.txt)
// -> frames (a short animation, each frame held for its own time, looping or stopping on the last one).
// The table is filled once at start-up by app code (app/face) and only read here; Face::step is pure, does
// bounded work (at most kMaxFrames frame advances and one event scan per tick) and never allocates.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "firmware/core/time.hpp"
#include "firmware/game/game.hpp"

namespace robogame::face {

inline constexpr std::size_t kWidth = 16;  // columns: the HT16K33's ROW outputs
inline constexpr std::size_t kHeight = 8;  // rows: its COM outputs
inline constexpr std::size_t kMaxExpressions = 16;
inline constexpr std::size_t kMaxFrames = 8;
inline constexpr std::size_t kMaxNameLength = 23;
inline constexpr std::uint8_t kNoExpression = 0xFF;

// Row y from the top (0..7); bit x of a row is column x from the left (0..15).
using Bitmap = std::array<std::uint16_t, kHeight>;

// What the game is doing, as far as the face cares. Order = the file's `map` names (to_string).
enum class Situation : std::uint8_t {
  kRoaming,          // Roam: looking around for someone to play with
  kPersonFound,      // Roam -> Approach, for event_hold
  kOffering,         // Approach: driving to the person with the ball
  kBallTaken,        // the game started (ball picked up), and Avoid before Evaluate
  kEvaluatingClose,  // Evaluate with the player nearer than close_distance
  kEvaluatingFar,    // Evaluate with the player farther away
  kBallReturned,     // period won (ball back in the cup), and Avoid after it
  kPeriodLost,       // an evaluation period expired, for event_hold
  kPlayerLost,       // the player went away (game abandoned, or lost while approaching), for event_hold
  kFault,            // a stop reason held for fault_delay (stale or faulty device, bad input)
  kPaused,           // the operator paused or stopped the robot
};
inline constexpr std::size_t kSituationCount = 11;

// The file's name of a situation ("roaming", "person_found", ...). Never fails ("?" for a bad value).
const char* to_string(Situation s);
// Returns true and sets `out` when `name` is a situation's name.
bool situation_from_string(std::string_view name, Situation& out);

struct FaceFrame {
  Bitmap bitmap{};
  std::uint16_t hold_ms = 200;  // how long the frame stays before the next
};

struct FaceExpression {
  std::array<char, kMaxNameLength + 1> name{};  // NUL-terminated
  bool loop = true;                             // else the last frame stays
  std::uint8_t frame_count = 0;
  std::array<FaceFrame, kMaxFrames> frames{};
  std::string_view name_view() const { return std::string_view(name.data()); }
};

constexpr std::array<std::uint8_t, kSituationCount> no_mapping() {
  std::array<std::uint8_t, kSituationCount> a{};
  a.fill(kNoExpression);
  return a;
}

// Everything the face file says, in fixed storage. A default table is empty: the face stays dark.
struct FaceTable {
  std::uint32_t version = 0;  // the file's format version; 0 = no table loaded
  std::uint16_t event_hold_ms = 2000;
  std::uint16_t fault_delay_ms = 300;
  std::uint16_t close_distance_mm = 1200;
  std::uint16_t distance_hysteresis_mm = 100;
  std::uint8_t expression_count = 0;
  std::array<FaceExpression, kMaxExpressions> expressions{};
  std::array<std::uint8_t, kSituationCount> expression_of = no_mapping();

  // The index of the expression called `name`, or kNoExpression.
  std::uint8_t find(std::string_view name) const;
  // The expression's name, or "" for kNoExpression or a bad index.
  std::string_view name_of(std::uint8_t expression) const;
};

// The frame a bitmap shows: the first expression and frame whose bitmap equals it (for the rig, which
// sees only the chip's RAM). Returns false when none does.
bool find_frame(const FaceTable& table, const Bitmap& bitmap, std::uint8_t& expression, std::uint8_t& frame);

struct FaceInputs {
  core::TimePoint now{};
  game::State state = game::State::kRoam;
  bool avoid_ends_game = false;
  bool person_present = false;
  double person_distance_m = 0.0;
  std::uint32_t stop_reasons = 0;  // the tick's stop reasons (any bit set counts)
  bool paused = false;             // the operator holds the robot (controller::Inputs::operator_hold)
  std::span<const game::GameEvent> events;
};

struct FaceOutput {
  Situation situation = Situation::kRoaming;
  std::uint8_t expression = kNoExpression;  // index into the table, kNoExpression when dark
  std::uint8_t frame = 0;
  Bitmap bitmap{};
  std::uint32_t changes = 0;  // how often the bitmap changed since start: a display writes when it moves
};

class Face {
 public:
  // Keeps a reference: the table must outlive the face and stay unchanged.
  explicit Face(const FaceTable& table) : table_(table) {}

  // Chooses this tick's situation, expression and frame. Never fails.
  void step(const FaceInputs& in, FaceOutput& out);

  // The situation of a tick (updates the timers of the transient situations). Exposed for tests.
  Situation situation(const FaceInputs& in);

 private:
  const FaceTable& table_;
  bool started_ = false;
  bool stopped_ = false;
  core::TimePoint stopped_since_{};
  bool transient_active_ = false;
  Situation transient_ = Situation::kRoaming;
  core::TimePoint transient_until_{};
  bool close_ = true;  // Evaluate: the latest close/far decision (kept while the player is not seen)
  std::uint8_t expression_ = kNoExpression;
  std::uint8_t frame_ = 0;
  core::TimePoint frame_since_{};
  Bitmap bitmap_{};
  std::uint32_t changes_ = 0;
};

}  // namespace robogame::face
