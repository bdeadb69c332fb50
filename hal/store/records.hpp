#pragma once
// The records the store persists. Plain structs with fixed sizes: the producer (the control loop's
// glue) fills them without allocating; the store's writer thread turns them into rows.

#include <cstdint>
#include <limits>

#include "firmware/cbr/case.hpp"

namespace robogame::store {

using GameId = std::uint64_t;  // assigned by Store::reserve_game_id(), > 0, never reused within one file

enum class GameResult : std::uint8_t {
  kRunning = 0,    // started, not yet ended (a crash leaves this; start-up turns it into kAbandoned)
  kPositive = 1,   // the player handed the ball back within the evaluation periods
  kNegative = 2,   // the game ended without the ball coming back
  kAbandoned = 3,  // the player left, the operator stopped it, or the robot lost power mid-game
};

// Text used in the database and in CSV exports: "running", "positive", "negative", "abandoned".
const char* game_result_name(GameResult result);
// Parses game_result_name()'s text. Returns false for anything else.
bool parse_game_result(const char* text, GameResult& out);

constexpr std::size_t kPlayerNameCapacity = 48;

struct PlayerRecord {
  cbr::PlayerId id = 0;
  char name[kPlayerNameCapacity] = {};  // NUL-terminated; truncated to fit
  std::int64_t created_wall_ns = 0;     // wall clock (UTC, ns since the epoch)
};

// One case as it stood at the end of an evaluation period, with the wall time of that update.
struct CaseUpdate {
  cbr::Case value;
  std::int64_t wall_ns = 0;
};

// A finished game (or one being started: then only id, player, start_wall_ns and psi_start matter).
struct StoredGame {
  GameId id = 0;
  cbr::PlayerId player = 0;
  std::int64_t start_wall_ns = 0;
  std::int64_t end_wall_ns = 0;
  std::int64_t duration_ns = 0;  // active play time (monotonic), may differ from end - start
  GameResult result = GameResult::kRunning;
  std::uint32_t evaluation_periods = 0;
  float psi_start = 0.5F;
  float psi_end = 0.5F;
};

// PSI of the player at the end of one evaluation period.
struct PsiSample {
  std::uint32_t period = 0;  // 0-based evaluation period index within the game
  std::int32_t t_ms = 0;     // since the game started
  float psi = 0.5F;
};

// Person and robot in the world frame at one instant. Stored as fixed-point (centimetres, 1e-4 rad): a few
// Hz is what a caregiver's report needs; the producer decimates.
struct PathSample {
  std::int32_t t_ms = 0;                                     // since the game started, non-decreasing
  float person_x = std::numeric_limits<float>::quiet_NaN();  // NaN = no person tracked at this instant
  float person_y = std::numeric_limits<float>::quiet_NaN();
  float robot_x = 0.0F;
  float robot_y = 0.0F;
  float robot_heading = 0.0F;
};

}  // namespace robogame::store
