#pragma once
// Helpers shared by the store tests and the crash-test child: temporary directories and a reference game
// that exercises every record kind.

#include <stdlib.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "hal/store/store.hpp"

namespace robogame::store::testing {

// A fresh directory under $TMPDIR (or /tmp), removed with everything in it on destruction.
class TempDir {
 public:
  // `base` = nullptr: $TMPDIR or /tmp.
  explicit TempDir(const char* base = nullptr) {
    if (base == nullptr) {
      base = std::getenv("TMPDIR");
    }
    std::string pattern = std::string(base != nullptr ? base : "/tmp") + "/robogame-store-XXXXXX";
    std::vector<char> buffer(pattern.begin(), pattern.end());
    buffer.push_back('\0');
    path_ = ::mkdtemp(buffer.data()) != nullptr ? std::string(buffer.data()) : std::string();
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

// The shape of one game: a reference game is 5 minutes with a path at 2 Hz and 4 evaluation periods that each
// update 12 cases of the player's base (new cases are added as ids grow).
struct GameShape {
  std::uint32_t evaluation_periods = 4;
  std::uint32_t cases_per_period = 12;
  std::uint32_t case_base_size = 250;
  std::uint32_t path_samples = 600;
  std::int32_t path_period_ms = 500;
  // The last period goes with the game end, in one transaction (as the service does: both come in the
  // same tick); false: a transaction of its own.
  bool last_period_with_end = true;
  // Cases of the player's base that each period deletes (as evictions do), before its updates.
  std::uint32_t removals_per_period = 0;
};

inline CaseUpdate make_case(cbr::PlayerId player, cbr::CaseId id, std::uint64_t game, std::uint32_t period) {
  CaseUpdate u;
  u.value.id = id;
  u.value.player = player;
  u.value.x = 0.5F + 0.01F * static_cast<float>(id % 200);
  u.value.y = -1.0F + 0.02F * static_cast<float>(id % 100);
  u.value.heading = std::fmod(0.1F * static_cast<float>(id), 3.0F);
  u.value.psi = std::fmod(0.37F * static_cast<float>(game + period + id), 1.0F);
  u.value.visits = static_cast<std::uint32_t>(game + period);
  u.value.updated_ns = static_cast<std::int64_t>(game * 1'000'000'000ULL + period);
  u.wall_ns = 1'700'000'000'000'000'000LL + static_cast<std::int64_t>(game) * 1'000'000'000LL;
  return u;
}

inline PathSample make_sample(std::uint32_t i, std::int32_t period_ms) {
  PathSample s;
  s.t_ms = static_cast<std::int32_t>(i) * period_ms;
  const float t = static_cast<float>(i) * 0.05F;
  if (i % 50 != 7) {  // now and then the tracker loses the person
    s.person_x = 2.0F * std::cos(t);
    s.person_y = 1.5F * std::sin(t);
  }
  s.robot_x = 0.5F * std::cos(0.5F * t);
  s.robot_y = 0.5F * std::sin(0.5F * t);
  s.robot_heading = std::fmod(t, 3.0F);
  return s;
}

// The case changes of one period of game `id` (player, shape and seed as given to play_game): the
// updates and the removed ids. Deterministic, so that a check can replay every committed period.
inline void period_changes(cbr::PlayerId player, const GameShape& shape, std::uint64_t seed, std::uint64_t id,
                           std::uint32_t period, std::vector<CaseUpdate>& updates,
                           std::vector<cbr::CaseId>& removed) {
  updates.clear();
  removed.clear();
  for (std::uint32_t k = 0; k < shape.cases_per_period; ++k) {
    const auto case_id =
        static_cast<cbr::CaseId>(1 + (seed * 7919 + id * 131 + period * 17 + k * 23) % shape.case_base_size);
    updates.push_back(make_case(player, case_id, id, period));
  }
  for (std::uint32_t k = 0; k < shape.removals_per_period; ++k) {
    removed.push_back(
        static_cast<cbr::CaseId>(1 + (seed * 613 + id * 37 + period * 11 + k * 101) % shape.case_base_size));
  }
}

// Submits one whole game to `store`, waiting (test harness only) whenever the queue is full, and calls
// `after_event` (when given) after each event that makes a transaction (every evaluation and the end;
// with last_period_with_end, the last evaluation and the end are one). Returns the id.
inline GameId play_game(Store& store, cbr::PlayerId player, const GameShape& shape, std::uint64_t seed = 0,
                        const std::function<void()>& after_event = {}) {
  const GameId id = store.reserve_game_id();
  const auto retry = [](auto&& submit) {
    for (int i = 0; i < 100000; ++i) {
      if (submit() != SubmitResult::kQueueFull) {
        return;
      }
      ::usleep(200);
    }
  };
  StoredGame game;
  game.id = id;
  game.player = player;
  game.start_wall_ns = 1'700'000'000'000'000'000LL + static_cast<std::int64_t>(id) * 400'000'000'000LL;
  game.psi_start = 0.5F;
  retry([&] { return store.submit_game_start(game); });
  const auto finish = [&] {
    game.end_wall_ns = game.start_wall_ns + 300'000'000'000LL;
    game.duration_ns = 295'000'000'000LL;
    game.result = id % 3 == 0 ? GameResult::kNegative : GameResult::kPositive;
    game.evaluation_periods = shape.evaluation_periods;
    game.psi_end = 0.5F + 0.05F * static_cast<float>(shape.evaluation_periods);
  };
  std::vector<CaseUpdate> updates;
  std::vector<cbr::CaseId> removed;
  std::vector<PathSample> samples;
  std::uint32_t next_sample = 0;
  for (std::uint32_t period = 0; period < shape.evaluation_periods; ++period) {
    period_changes(player, shape, seed, id, period, updates, removed);
    const PsiSample psi{period, static_cast<std::int32_t>((period + 1) * 60'000),
                        0.5F + 0.05F * static_cast<float>(period)};
    // The path arrives in pieces during the game.
    const std::uint32_t until = shape.path_samples * (period + 1) / shape.evaluation_periods;
    samples.clear();
    for (; next_sample < until; ++next_sample) {
      samples.push_back(make_sample(next_sample, shape.path_period_ms));
    }
    if (period + 1 == shape.evaluation_periods && shape.last_period_with_end) {
      retry([&] { return store.submit_path(id, samples); });
      finish();
      retry([&] { return store.submit_game_end(game, psi, updates, removed); });
      if (after_event) {
        after_event();
      }
      return id;
    }
    retry([&] { return store.submit_evaluation(id, psi, updates, removed); });
    retry([&] { return store.submit_path(id, samples); });
    if (after_event) {
      after_event();
    }
  }
  finish();
  retry([&] { return store.submit_game_end(game); });
  if (after_event) {
    after_event();
  }
  return id;
}

}  // namespace robogame::store::testing
