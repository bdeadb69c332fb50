#pragma once
// The game's persistence as the service and the simulator both use it: the one piece of code between the
// controller's game events and hal/store.
//   open   the store at [store] path (checks, migrations; a damaged file is moved aside by the store with
//          one log line and the game starts from an empty base; a store that cannot open at all disables
//          persistence and the game goes on without it)
//   load   the stored case base into the controller's fixed arena; game ids continue after the stored ones
//   record once per tick after Controller::step, from that tick's Inputs and Outputs only: game start,
//          one evaluation per period (the case changes the tick handed out and the PSI), path samples
//          while a game runs, game end. Never blocks, never allocates: a submission the store's queue
//          refuses is counted, not waited for.
//   close  a game still running is ended as abandoned (the operator stopped it); the case changes the core
//          has not handed out yet are stored; everything queued is committed, then the store is closed.
// on_durable(id) is called on the store's writer thread once game `id` is committed (docs/storage.md,
// invariant A): the service logs `committed game ID`, the simulator prints it.

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "firmware/controller/controller.hpp"
#include "hal/store/store.hpp"

namespace robogame::app {

struct GameRecorderParams {
  store::StoreParams store;  // its on_game_durable is set by the recorder
  // One path sample (person and robot) per interval while a game runs; 0.5 s matches the store's
  // max_path_samples_per_game of 7200 for an hour.
  core::Duration path_interval = core::from_seconds(0.5);
  // How long close() waits for the writer to commit what is queued.
  std::chrono::milliseconds close_timeout{10000};
};

struct GameRecorderCounters {
  std::uint64_t games_started = 0;
  std::uint64_t games_ended = 0;
  std::uint64_t evaluations = 0;
  std::uint64_t case_updates = 0;  // handed to the store with the evaluations
  std::uint64_t path_samples = 0;  // taken (handed to the store in batches)
  std::uint64_t refused = 0;       // submissions the store refused: queue full, disabled or invalid
  // Case changes stored apart from their period: the core's carry-over (more than one tick hands out),
  // more than max_cases_per_evaluation in one tick, the rest at close.
  std::uint64_t cases_apart = 0;
};

// How many changes split_case_changes() wrote.
struct SplitChanges {
  std::size_t updates = 0;  // written to the front of `updates`
  std::size_t removed = 0;  // written to the front of `removed`
};

// Splits case changes (as the core hands them out) into the store's form: `updates` (upserts, stamped
// `wall_ns`) and `removed` (ids of evicted cases). Both must hold changes.size() entries (checked: what
// does not fit is left out and not counted). Never allocates. Returns the counts; never fails.
SplitChanges split_case_changes(std::span<const cbr::CaseChange> changes,
                                std::span<store::CaseUpdate> updates, std::span<cbr::CaseId> removed,
                                std::int64_t wall_ns);

class GameRecorder {
 public:
  using DurableCallback = std::function<void(store::GameId)>;

  // Opens the store. `wall_offset_ns` turns the controller's time into wall time (UTC ns since the epoch)
  // for the stored rows: wall = offset + to_ns(t). Returns a recorder in any case; when the store could not
  // be opened (logged by the store at error level) it is disabled and every submission is counted as
  // refused. Never throws.
  static std::unique_ptr<GameRecorder> open(const GameRecorderParams& params, std::int64_t wall_offset_ns,
                                            DurableCallback on_durable);
  ~GameRecorder();
  GameRecorder(const GameRecorder&) = delete;
  GameRecorder& operator=(const GameRecorder&) = delete;

  // Start-up, before start() and the first tick: copies the stored cases of every player into the
  // controller's case base (Controller::load_case) and makes its game ids continue after the stored ones.
  // Logs one line. Returns the number of cases loaded (0 when the store is disabled or empty).
  std::size_t load(controller::Controller& controller);
  // Starts the store's writer thread. Returns nothing; a disabled store stays disabled.
  void start();

  // One tick, after Controller::step with `in` and `out`: submits this tick's game events, the case
  // changes it handed out (out.case_changes) and the path sample. Reads nothing else of the controller.
  // Never blocks, never allocates, never fails (refusals are counted).
  void record(const controller::Inputs& in, const controller::Outputs& out);

  // Ends a running game as abandoned at `now`, submits the case changes the controller has not handed out
  // yet (Controller::export_remaining_case_changes: made since the last period end), lets the writer
  // commit everything queued (at most params.close_timeout) and closes the store. Returns true when the
  // queue was drained in time (events the store gave up on are in its counters); false when it timed out.
  // Later calls do nothing.
  bool close(core::TimePoint now, controller::Controller& controller);

  bool enabled() const { return !disabled_; }
  // How opening the store ended: kOk, or why it is disabled (kBusy: another process writes the file).
  store::StatusCode open_status() const { return open_status_; }
  // Has the store's writer thread write a consistent copy of the file to `dest` (store::Store::write_copy),
  // waiting at most `timeout`: how robogame-tool reads the file while the service has it. Any thread but
  // the loop's; safe against a concurrent close(). Returns ok, or the error (kDisabled without a store).
  store::Status write_copy(const std::string& dest, std::chrono::milliseconds timeout);
  // Store counters (zeros after close()). Any thread.
  store::StoreCounters store_counters() const;
  const GameRecorderCounters& counters() const { return counters_; }
  // "disabled" (no persistence), "degraded" (persisting, but something was lost since the start: an event
  // given up or refused, cases or path samples dropped) or "ok". Never fails.
  const char* health() const;
  // One `store:` log line: health(), games, evaluations, queue refusals, commit failures, lost events.
  // Async log.
  void log_health() const;

 private:
  GameRecorder(const GameRecorderParams& params, std::int64_t wall_offset_ns);
  std::int64_t wall_ns(core::TimePoint t) const { return wall_offset_ns_ + core::to_ns(t); }
  std::int32_t game_ms(core::TimePoint t) const;
  void count(store::SubmitResult r);
  void on_game_started(const game::GameEvent& e);
  // The first of `changes` that the buffers hold, in the store's form; the rest are stored apart.
  SplitChanges take_changes(std::span<const cbr::CaseChange> changes, core::TimePoint t);
  // Changes in cases-only transactions of at most the buffers' size each.
  void submit_apart(std::span<const cbr::CaseChange> changes, core::TimePoint t);
  // `changes`: what the tick handed out with the period. `game_ends_now`: the game's end comes in the
  // same tick; the period then goes into its transaction.
  void on_period_ended(const game::GameEvent& e, std::span<const cbr::CaseChange> changes,
                       bool game_ends_now);
  void on_game_ended(const game::GameEvent& e, game::Result result);
  void sample_path(const controller::Inputs& in, const controller::Outputs& out);
  void flush_path();

  GameRecorderParams params_;
  std::int64_t wall_offset_ns_;
  std::unique_ptr<store::Store> store_;
  std::mutex copy_mutex_;  // write_copy() against close()'s reset of store_
  bool disabled_ = false;
  store::StatusCode open_status_ = store::StatusCode::kOk;

  // The game being played (in_game_), as it will be stored.
  bool in_game_ = false;
  store::StoredGame game_{};
  core::TimePoint game_start_{};
  core::TimePoint next_path_{};
  std::uint32_t periods_ = 0;
  float last_psi_ = 0.5F;
  // The last period, taken and waiting for the game end of the same tick.
  bool period_held_ = false;
  store::PsiSample held_psi_{};
  SplitChanges held_{};

  // Buffers sized at open (max_cases_per_evaluation): the loop side never allocates.
  std::vector<store::CaseUpdate> updates_;
  std::vector<cbr::CaseId> removed_;
  std::array<store::PathSample, store::Store::kPathSamplesPerMessage> path_{};
  std::size_t path_count_ = 0;

  GameRecorderCounters counters_;
};

}  // namespace robogame::app
