#pragma once
// The store as the control loop sees it: submit calls that never block and never allocate, a writer thread
// that turns them into one SQLite transaction per game event, and counters for the health report.
//
// Producer contract: one thread (the loop) calls the submit_* functions. Each either queues the whole event
// or refuses it (QueueFull, counted in StoreCounters::queue_full); a refused event is lost, which the
// counters report. Writer contract: events are committed in submission order; a game is acknowledged (the
// on_game_durable callback, games_durable, last_durable_game) only after the COMMIT holding its result has
// returned from SQLite with synchronous=FULL, i.e. after the WAL was fsynced. See docs/storage.md.
//
// Usage:
//   Status st; OpenReport report;
//   auto store = Store::open(params, st, report);   // never null; disabled when st is not ok
//   store->load_cases(0, arena, n, total);          // before start(): fills the case base's arena
//   store->start();                                 // starts the writer thread
//   GameId id = store->reserve_game_id();
//   store->submit_game_start({.id = id, ...});
//   store->submit_evaluation(id, psi, updates, removed);  // once per evaluation period
//   store->submit_path(id, samples);                // as often as convenient, batched by the writer
//   store->submit_game_end({.id = id, .result = ...}, last_psi, updates, removed);  // with the last period
//   ...  ~Store() commits what is queued, then stops.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "hal/queue/spsc_queue.hpp"
#include "hal/store/database.hpp"
#include "hal/store/records.hpp"
#include "hal/store/status.hpp"

namespace robogame::store {

struct StoreParams {
  DatabaseParams database;
  int commit_attempts = 3;                       // tries per event before it is given up (>= 1)
  std::chrono::milliseconds retry_backoff{50};   // wait after a failed try, doubled each time
  std::size_t max_path_samples_per_game = 7200;  // 1 h at 2 Hz; more samples are dropped and counted
  std::size_t max_cases_per_evaluation =
      2048;  // more updates (or removals) in one period are dropped and counted
  // Called on the writer thread once a game's result is durable. Must not block for long.
  std::function<void(GameId)> on_game_durable;
};

// Snapshot of the store's counters. All are totals since open.
struct StoreCounters {
  std::uint64_t events_queued = 0;    // submit calls accepted
  std::uint64_t queue_full = 0;       // submit calls refused because the queue was full (event lost)
  std::uint64_t disabled_drops = 0;   // submit calls refused because persistence is disabled
  std::uint64_t transactions = 0;     // committed transactions
  std::uint64_t commit_failures = 0;  // failed tries (each is logged and retried)
  std::uint64_t events_lost = 0;      // events given up after commit_attempts tries
  std::uint64_t games_durable = 0;    // game results committed
  GameId last_durable_game = 0;
  std::uint64_t path_samples_dropped = 0;
  std::uint64_t cases_dropped = 0;
  std::uint64_t bytes_written = 0;  // through the counting VFS, all stores of the process
  bool disabled = false;
};

enum class SubmitResult { kQueued, kQueueFull, kDisabled, kInvalid };

class Store {
 public:
  // Messages; an evaluation of k updates and r removals takes k/16 + r/128 + 1 (rounded up).
  static constexpr std::size_t kQueueCapacity = 256;
  static constexpr std::size_t kCasesPerMessage = 16;
  static constexpr std::size_t kRemovalsPerMessage = 128;
  static constexpr std::size_t kPathSamplesPerMessage = 32;

  // Opens the database (Database::open: checks, migrations, move-aside of a corrupt file). Returns a store in
  // any case: on failure `status` says why, the store is disabled (submits return kDisabled, counted) and
  // the game goes on without persistence. Never throws.
  static std::unique_ptr<Store> open(StoreParams params, Status& status, OpenReport& report);

  ~Store();
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  // Start-up only, before start(): copies the stored cases of `player` (0 = all) into the case base's arena.
  // Returns ok with count/total (total > count: arena too small), kDisabled, or kInvalid after start().
  Status load_cases(cbr::PlayerId player, std::span<cbr::Case> arena, std::size_t& count, std::size_t& total);

  // Starts the writer thread (once). Until then submissions wait in the queue.
  void start();

  // ---- producer side: one thread, never blocks, never allocates ----
  // Returns a new game id (> 0) that no stored game has. Never fails.
  GameId reserve_game_id() { return next_game_id_.fetch_add(1, std::memory_order_relaxed); }
  SubmitResult submit_player(const PlayerRecord& player);
  // Announces a game. Its row (state running) is written with its first evaluation period, so a crash
  // after that leaves it abandoned, and a crash before it leaves no trace of it (nothing was learnt yet).
  SubmitResult submit_game_start(const StoredGame& game);
  // One transaction for the period: every case update, the deletion of the cases the base evicted
  // (`removed`: the kRemove changes of cbr::CaseBase::export_changes) and the PSI sample; after it the file
  // holds the case base as exported. kInvalid when the changes exceed what the queue could ever hold.
  SubmitResult submit_evaluation(GameId game, const PsiSample& psi, std::span<const CaseUpdate> cases,
                                 std::span<const cbr::CaseId> removed = {});
  // Path samples, held by the writer until the game ends. kInvalid for more than the queue could ever hold.
  SubmitResult submit_path(GameId game, std::span<const PathSample> samples);
  // One transaction: the result row and the path. Acknowledged once durable.
  SubmitResult submit_game_end(const StoredGame& game);
  // The game's last evaluation period (as submit_evaluation) and its end in one transaction: they come in
  // the same tick, and one commit less per game spares the flash (docs/storage.md, "Measured"). All of it
  // is queued or none. Acknowledged once durable.
  SubmitResult submit_game_end(const StoredGame& game, const PsiSample& last_psi,
                               std::span<const CaseUpdate> last_cases,
                               std::span<const cbr::CaseId> removed = {});

  // ---- any thread ----
  StoreCounters counters() const;
  // The last error the writer met ("" when none). Allocates: not for the loop.
  std::string last_error() const;
  // Has the writer thread write a consistent copy of the file to `dest` (Database::write_copy: atomic, a
  // file that did not exist), between two transactions, and waits for it at most `timeout`. For the
  // control socket's thread and tests, not for the loop. Returns ok once `dest` is complete; kDisabled
  // without a file; kBusy when another copy is under way or the writer did not get to it
  // within `timeout` (then it is withdrawn if not begun); or the copy's error.
  Status write_copy(const std::string& dest, std::chrono::milliseconds timeout);
  // Waits until everything queued so far is processed or `timeout` passes. Returns true when drained.
  // For tests and shutdown, not for the loop.
  bool wait_idle(std::chrono::milliseconds timeout);

 private:
  struct CaseChunk {
    GameId game = 0;
    std::uint32_t count = 0;
    CaseUpdate cases[kCasesPerMessage];
  };
  struct RemovalChunk {
    GameId game = 0;
    std::uint32_t count = 0;
    cbr::CaseId ids[kRemovalsPerMessage];
  };
  struct EvaluationEnd {
    GameId game = 0;
    PsiSample psi;
  };
  struct PathChunk {
    GameId game = 0;
    std::uint32_t count = 0;
    PathSample samples[kPathSamplesPerMessage];
  };
  struct GameStart {
    StoredGame game;
  };
  struct GameEnd {
    StoredGame game;
    bool with_period = false;  // the pending case changes and `psi` are the game's last period
    PsiSample psi;
  };
  using Message = std::variant<std::monostate, PlayerRecord, GameStart, CaseChunk, RemovalChunk,
                               EvaluationEnd, PathChunk, GameEnd>;

  explicit Store(StoreParams params);
  SubmitResult admit(std::size_t messages);
  // Messages that one period's changes take.
  static std::size_t period_messages(std::span<const CaseUpdate> cases, std::span<const cbr::CaseId> removed);
  // Queues `items` in messages of type Chunk, N to a message (its `game`, `count` and array `field`).
  template <typename Chunk, typename Item, std::size_t N>
  void push_chunks(GameId game, std::span<const Item> items, Item (Chunk::*field)[N]);
  // Queues one period's changes (after admit()).
  void push_period(GameId game, std::span<const CaseUpdate> cases, std::span<const cbr::CaseId> removed);
  // Writer side: makes the pending period changes belong to `game`, dropping (and counting) another game's.
  void own_pending_period(GameId game);
  void drop_pending_period();
  void notify_writer();
  void writer_main();
  void handle(const Message& message);
  // Runs one transaction with retries. Returns true when it committed.
  bool run_transaction(const char* what, const std::function<Status(Database&)>& body);
  void record_error(const std::string& message);

  StoreParams params_;
  std::unique_ptr<Database> db_;
  std::vector<GameId> games_to_mark_abandoned_;  // writer side; see OpenReport
  bool reopen_ = false;  // the last try failed: replace db_'s connection before the next one
  bool disabled_ = false;
  bool started_ = false;
  hal::SpscQueue<Message, kQueueCapacity> queue_;
  std::atomic<GameId> next_game_id_{1};
  std::atomic<std::uint64_t> processed_{0};
  std::atomic<bool> stop_{false};
  std::thread writer_;

  // Writer-side buffers (allocated at open, reused).
  GameId pending_cases_game_ = 0;
  std::vector<CaseUpdate> pending_cases_;
  std::vector<cbr::CaseId> pending_removed_;
  std::optional<StoredGame> pending_start_;  // announced, not yet written
  GameId pending_path_game_ = 0;
  std::vector<PathSample> pending_path_;

  std::atomic<std::uint64_t> events_queued_{0};
  std::atomic<std::uint64_t> queue_full_{0};
  std::atomic<std::uint64_t> disabled_drops_{0};
  std::atomic<std::uint64_t> transactions_{0};
  std::atomic<std::uint64_t> commit_failures_{0};
  std::atomic<std::uint64_t> events_lost_{0};
  std::atomic<std::uint64_t> games_durable_{0};
  std::atomic<GameId> last_durable_game_{0};
  std::atomic<std::uint64_t> path_samples_dropped_{0};
  std::atomic<std::uint64_t> cases_dropped_{0};

  // One copy request at a time (write_copy), handed to the writer thread.
  void serve_copy_request();
  std::mutex copy_mutex_;
  std::condition_variable copy_done_;
  enum class CopyState { kNone, kRequested, kRunning, kDone } copy_state_ = CopyState::kNone;
  std::string copy_dest_;
  Status copy_result_;

  mutable std::mutex error_mutex_;
  std::string last_error_;
};

}  // namespace robogame::store
