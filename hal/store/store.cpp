#include "hal/store/store.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "hal/store/io_vfs.hpp"

namespace robogame::store {

namespace {

std::size_t chunks_for(std::size_t n, std::size_t per_chunk) {
  return (n + per_chunk - 1) / per_chunk;
}

}  // namespace

Store::Store(StoreParams params) : params_(std::move(params)) {
  params_.commit_attempts = std::max(params_.commit_attempts, 1);
}

std::unique_ptr<Store> Store::open(StoreParams params, Status& status, OpenReport& report) {
  register_vfs();
  std::unique_ptr<Store> store(new Store(std::move(params)));
  status = Database::open(store->params_.database, store->db_, report);
  if (!status.is_ok()) {
    store->disabled_ = true;
    store->db_.reset();
    store->record_error(status.message);
    spdlog::error("store: persistence disabled: {}", status.message);
    return store;
  }
  GameId max_id = 0;
  if (Status s = store->db_->max_game_id(max_id); !s.is_ok()) {
    status = s;
    store->disabled_ = true;
    store->db_.reset();
    store->record_error(s.message);
    spdlog::error("store: persistence disabled: {}", s.message);
    return store;
  }
  store->next_game_id_.store(max_id + 1, std::memory_order_relaxed);
  store->games_to_mark_abandoned_ = report.games_to_mark_abandoned;
  store->pending_cases_.reserve(store->params_.max_cases_per_evaluation);
  store->pending_removed_.reserve(store->params_.max_cases_per_evaluation);
  store->pending_path_.reserve(store->params_.max_path_samples_per_game);
  if (report.games_marked_abandoned > 0) {
    spdlog::info("store: {} game(s) interrupted by a stop were marked abandoned",
                 report.games_marked_abandoned);
  }
  return store;
}

Store::~Store() {
  if (writer_.joinable()) {
    stop_.store(true, std::memory_order_release);
    notify_writer();
    writer_.join();
  }
}

Status Store::load_cases(cbr::PlayerId player, std::span<cbr::Case> arena, std::size_t& count,
                         std::size_t& total) {
  count = 0;
  total = 0;
  if (disabled_) {
    return Status::error(StatusCode::kDisabled, "persistence is disabled");
  }
  if (started_) {
    return Status::error(StatusCode::kInvalid, "load_cases() is for start-up, before start()");
  }
  return db_->load_cases(player, arena, count, total);
}

void Store::start() {
  if (started_ || disabled_) {
    return;
  }
  started_ = true;
  writer_ = std::thread([this] { writer_main(); });
}

SubmitResult Store::admit(std::size_t messages) {
  if (disabled_) {
    disabled_drops_.fetch_add(1, std::memory_order_relaxed);
    return SubmitResult::kDisabled;
  }
  if (messages > kQueueCapacity) {
    return SubmitResult::kInvalid;
  }
  if (queue_.free_slots() < messages) {
    queue_full_.fetch_add(1, std::memory_order_relaxed);
    return SubmitResult::kQueueFull;
  }
  events_queued_.fetch_add(1, std::memory_order_relaxed);
  return SubmitResult::kQueued;
}

void Store::notify_writer() {
  queue_.notify_consumer();
}

SubmitResult Store::submit_player(const PlayerRecord& player) {
  const SubmitResult r = admit(1);
  if (r == SubmitResult::kQueued) {
    queue_.push(Message{player});
    notify_writer();
  }
  return r;
}

SubmitResult Store::submit_game_start(const StoredGame& game) {
  if (game.id == 0) {
    return SubmitResult::kInvalid;
  }
  const SubmitResult r = admit(1);
  if (r == SubmitResult::kQueued) {
    queue_.push(Message{GameStart{game}});
    notify_writer();
  }
  return r;
}

std::size_t Store::period_messages(std::span<const CaseUpdate> cases, std::span<const cbr::CaseId> removed) {
  return chunks_for(cases.size(), kCasesPerMessage) + chunks_for(removed.size(), kRemovalsPerMessage);
}

template <typename Chunk, typename Item, std::size_t N>
void Store::push_chunks(GameId game, std::span<const Item> items, Item (Chunk::*field)[N]) {
  Message message{Chunk{}};
  auto& chunk = std::get<Chunk>(message);
  chunk.game = game;
  for (std::size_t i = 0; i < items.size(); i += N) {
    chunk.count = static_cast<std::uint32_t>(std::min(N, items.size() - i));
    std::copy_n(items.begin() + static_cast<std::ptrdiff_t>(i), chunk.count, chunk.*field);
    queue_.push(message);
  }
}

void Store::push_period(GameId game, std::span<const CaseUpdate> cases,
                        std::span<const cbr::CaseId> removed) {
  push_chunks(game, cases, &CaseChunk::cases);
  push_chunks(game, removed, &RemovalChunk::ids);
}

SubmitResult Store::submit_evaluation(GameId game, const PsiSample& psi, std::span<const CaseUpdate> cases,
                                      std::span<const cbr::CaseId> removed) {
  const SubmitResult r = admit(period_messages(cases, removed) + 1);
  if (r != SubmitResult::kQueued) {
    return r;
  }
  push_period(game, cases, removed);
  queue_.push(Message{EvaluationEnd{game, psi}});
  notify_writer();
  return r;
}

SubmitResult Store::submit_path(GameId game, std::span<const PathSample> samples) {
  if (samples.empty()) {
    return SubmitResult::kQueued;
  }
  const SubmitResult r = admit(chunks_for(samples.size(), kPathSamplesPerMessage));
  if (r != SubmitResult::kQueued) {
    return r;
  }
  push_chunks(game, samples, &PathChunk::samples);
  notify_writer();
  return r;
}

SubmitResult Store::submit_game_end(const StoredGame& game) {
  if (game.id == 0 || game.result == GameResult::kRunning) {
    return SubmitResult::kInvalid;
  }
  const SubmitResult r = admit(1);
  if (r == SubmitResult::kQueued) {
    queue_.push(Message{GameEnd{game, false, PsiSample{}}});
    notify_writer();
  }
  return r;
}

SubmitResult Store::submit_game_end(const StoredGame& game, const PsiSample& last_psi,
                                    std::span<const CaseUpdate> last_cases,
                                    std::span<const cbr::CaseId> removed) {
  if (game.id == 0 || game.result == GameResult::kRunning) {
    return SubmitResult::kInvalid;
  }
  const SubmitResult r = admit(period_messages(last_cases, removed) + 1);
  if (r == SubmitResult::kQueued) {
    push_period(game.id, last_cases, removed);
    queue_.push(Message{GameEnd{game, true, last_psi}});
    notify_writer();
  }
  return r;
}

StoreCounters Store::counters() const {
  StoreCounters c;
  c.events_queued = events_queued_.load(std::memory_order_relaxed);
  c.queue_full = queue_full_.load(std::memory_order_relaxed);
  c.disabled_drops = disabled_drops_.load(std::memory_order_relaxed);
  c.transactions = transactions_.load(std::memory_order_relaxed);
  c.commit_failures = commit_failures_.load(std::memory_order_relaxed);
  c.events_lost = events_lost_.load(std::memory_order_relaxed);
  c.games_durable = games_durable_.load(std::memory_order_relaxed);
  c.last_durable_game = last_durable_game_.load(std::memory_order_relaxed);
  c.path_samples_dropped = path_samples_dropped_.load(std::memory_order_relaxed);
  c.cases_dropped = cases_dropped_.load(std::memory_order_relaxed);
  const std::string& vfs = params_.database.vfs;
  if (!vfs.empty()) {
    // Every VFS of ours ends in the counting one (the tests' fault VFS wraps it).
    c.bytes_written = IoVfs::counting().counters().bytes_written;
  }
  c.disabled = disabled_;
  return c;
}

std::string Store::last_error() const {
  std::lock_guard lock(error_mutex_);
  return last_error_;
}

bool Store::wait_idle(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (processed_.load(std::memory_order_acquire) != queue_.pushed()) {
    if (std::chrono::steady_clock::now() >= deadline) {
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

Status Store::write_copy(const std::string& dest, std::chrono::milliseconds timeout) {
  if (disabled_) {  // set at open only: no race with this thread
    return Status::error(StatusCode::kDisabled, "no copy: the store has no open file");
  }
  std::unique_lock lock(copy_mutex_);
  if (copy_state_ != CopyState::kNone) {
    return Status::error(StatusCode::kBusy, "no copy: another copy is under way");
  }
  copy_state_ = CopyState::kRequested;
  copy_dest_ = dest;
  queue_.notify_consumer();
  const bool done = copy_done_.wait_for(lock, timeout, [&] { return copy_state_ == CopyState::kDone; });
  if (!done && copy_state_ == CopyState::kRequested) {
    copy_state_ = CopyState::kNone;  // withdrawn before the writer began it
    return Status::error(StatusCode::kBusy, "no copy: the store's writer did not get to it within " +
                                                std::to_string(timeout.count()) + " ms");
  }
  if (!done) {
    copy_done_.wait(lock, [&] { return copy_state_ == CopyState::kDone; });  // begun: let it finish
  }
  copy_state_ = CopyState::kNone;
  return copy_result_;
}

void Store::serve_copy_request() {
  std::string dest;
  {
    std::lock_guard lock(copy_mutex_);
    if (copy_state_ != CopyState::kRequested) {
      return;
    }
    copy_state_ = CopyState::kRunning;
    dest = copy_dest_;
  }
  Status result = db_ != nullptr
                      ? db_->write_copy(dest)
                      : Status::error(StatusCode::kDisabled, "no copy: the store has no open file");
  if (!result.is_ok()) {
    spdlog::warn("store: {}", result.message);
  }
  {
    std::lock_guard lock(copy_mutex_);
    copy_result_ = std::move(result);
    copy_state_ = CopyState::kDone;
  }
  copy_done_.notify_all();
}

void Store::record_error(const std::string& message) {
  std::lock_guard lock(error_mutex_);
  last_error_ = message;
}

void Store::writer_main() {
  Message message;
  for (;;) {
    const std::uint32_t seen = queue_.wake_token();
    while (queue_.pop(message)) {
      handle(message);
      processed_.fetch_add(1, std::memory_order_release);
    }
    serve_copy_request();
    if (stop_.load(std::memory_order_acquire)) {
      if (queue_.popped() == queue_.pushed()) {
        return;
      }
      continue;
    }
    queue_.wait(seen);
  }
}

bool Store::run_transaction(const char* what, const std::function<Status(Database&)>& body) {
  std::chrono::milliseconds backoff = params_.retry_backoff;
  for (int attempt = 1; attempt <= params_.commit_attempts; ++attempt) {
    Status s;
    if (db_ == nullptr || reopen_) {
      reopen_ = false;
      s = Database::reopen(params_.database, db_);  // keeps the writer lock of the old connection
    }
    if (s.is_ok() && !games_to_mark_abandoned_.empty()) {
      // Left over from a start on a full disk (Database::open): the same write, before the event's own.
      std::uint64_t marked = 0;
      s = db_->mark_games_abandoned(games_to_mark_abandoned_, marked);
      if (s.is_ok()) {
        spdlog::info("store: {} game(s) interrupted by a stop were marked abandoned", marked);
        games_to_mark_abandoned_.clear();
      }
    }
    if (s.is_ok()) {
      s = body(*db_);
      if (s.is_ok()) {
        transactions_.fetch_add(1, std::memory_order_relaxed);
        return true;
      }
    }
    commit_failures_.fetch_add(1, std::memory_order_relaxed);
    std::string message = std::string(what) + " (try " + std::to_string(attempt) + " of " +
                          std::to_string(params_.commit_attempts) + "): " + s.message;
    spdlog::warn("store: {}", message);
    record_error(message);
    if (s.code == StatusCode::kInvalid) {
      break;
    }
    // After an I/O error the connection's view of the file is suspect: the next try starts again from the
    // file on a new connection.
    reopen_ = true;
    if (attempt < params_.commit_attempts) {
      std::this_thread::sleep_for(backoff);
      backoff *= 2;
    }
  }
  events_lost_.fetch_add(1, std::memory_order_relaxed);
  spdlog::error("store: gave up on {}; the event is lost (see the counters)", what);
  return false;
}

void Store::drop_pending_period() {
  cases_dropped_.fetch_add(pending_cases_.size() + pending_removed_.size(), std::memory_order_relaxed);
  pending_cases_.clear();
  pending_removed_.clear();
}

void Store::own_pending_period(GameId game) {
  if (game != pending_cases_game_) {
    drop_pending_period();  // another game's period whose end never came (refused): counted
    pending_cases_game_ = game;
  }
}

namespace {

// Appends up to what fits below `limit` to `pending`; counts the rest as dropped.
template <typename T>
void take_up_to(std::vector<T>& pending, const T* items, std::size_t count, std::size_t limit,
                std::atomic<std::uint64_t>& dropped) {
  const std::size_t room = limit - std::min(limit, pending.size());
  const std::size_t take = std::min(room, count);
  pending.insert(pending.end(), items, items + take);
  dropped.fetch_add(count - take, std::memory_order_relaxed);
}

}  // namespace

void Store::handle(const Message& message) {
  if (const auto* player = std::get_if<PlayerRecord>(&message)) {
    run_transaction("store player", [&](Database& db) { return db.upsert_player(*player); });
  } else if (const auto* start = std::get_if<GameStart>(&message)) {
    if (!pending_path_.empty() && pending_path_game_ != start->game.id) {
      path_samples_dropped_.fetch_add(pending_path_.size(), std::memory_order_relaxed);
    }
    pending_path_.clear();
    pending_path_game_ = start->game.id;
    pending_start_ = start->game;
  } else if (const auto* cases = std::get_if<CaseChunk>(&message)) {
    own_pending_period(cases->game);
    take_up_to(pending_cases_, cases->cases, cases->count, params_.max_cases_per_evaluation, cases_dropped_);
  } else if (const auto* removals = std::get_if<RemovalChunk>(&message)) {
    own_pending_period(removals->game);
    take_up_to(pending_removed_, removals->ids, removals->count, params_.max_cases_per_evaluation,
               cases_dropped_);
  } else if (const auto* evaluation = std::get_if<EvaluationEnd>(&message)) {
    own_pending_period(evaluation->game);
    const StoredGame* started =
        pending_start_.has_value() && pending_start_->id == evaluation->game ? &*pending_start_ : nullptr;
    if (!run_transaction("store evaluation period", [&](Database& db) {
          return db.commit_evaluation(evaluation->game, evaluation->psi, pending_cases_, started,
                                      pending_removed_);
        })) {
      drop_pending_period();
    }
    if (started != nullptr) {
      pending_start_.reset();
    }
    pending_cases_.clear();
    pending_removed_.clear();
    pending_cases_game_ = 0;
  } else if (const auto* path = std::get_if<PathChunk>(&message)) {
    if (path->game != pending_path_game_) {
      path_samples_dropped_.fetch_add(pending_path_.size(), std::memory_order_relaxed);
      pending_path_.clear();
      pending_path_game_ = path->game;
    }
    take_up_to(pending_path_, path->samples, path->count, params_.max_path_samples_per_game,
               path_samples_dropped_);
  } else if (const auto* end = std::get_if<GameEnd>(&message)) {
    const std::span<const PathSample> samples = pending_path_game_ == end->game.id
                                                    ? std::span<const PathSample>(pending_path_)
                                                    : std::span<const PathSample>();
    if (end->with_period) {
      own_pending_period(end->game.id);
    }
    const PsiSample* last_psi = end->with_period ? &end->psi : nullptr;
    if (run_transaction("store game result", [&](Database& db) {
          return db.commit_game_end(end->game, samples, last_psi, pending_cases_, pending_removed_);
        })) {
      games_durable_.fetch_add(1, std::memory_order_relaxed);
      last_durable_game_.store(end->game.id, std::memory_order_relaxed);
      if (params_.on_game_durable) {
        params_.on_game_durable(end->game.id);
      }
    } else if (end->with_period) {
      drop_pending_period();
    }
    if (end->with_period) {
      pending_cases_.clear();
      pending_removed_.clear();
      pending_cases_game_ = 0;
    }
    pending_path_.clear();
    pending_path_game_ = 0;
    if (pending_start_.has_value() && pending_start_->id == end->game.id) {
      pending_start_.reset();
    }
  }
}

}  // namespace robogame::store
