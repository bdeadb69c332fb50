#include "app/game_store/game_recorder.hpp"

#include <algorithm>
#include <cmath>

#include <spdlog/spdlog.h>

namespace robogame::app {

namespace {

store::GameResult stored_result(game::Result r) {
  switch (r) {
    case game::Result::kPositive:
      return store::GameResult::kPositive;
    case game::Result::kNegative:
      return store::GameResult::kNegative;
    case game::Result::kAbandoned:
    case game::Result::kNone:
      break;
  }
  return store::GameResult::kAbandoned;
}

}  // namespace

GameRecorder::GameRecorder(const GameRecorderParams& params, std::int64_t wall_offset_ns)
    : params_(params), wall_offset_ns_(wall_offset_ns) {}

GameRecorder::~GameRecorder() = default;

std::unique_ptr<GameRecorder> GameRecorder::open(const GameRecorderParams& params,
                                                 std::int64_t wall_offset_ns, DurableCallback on_durable) {
  std::unique_ptr<GameRecorder> r(new GameRecorder(params, wall_offset_ns));
  store::StoreParams sp = params.store;
  sp.on_game_durable = std::move(on_durable);
  store::Status status;
  store::OpenReport report;
  // The store logs a disabled store and a moved-aside file itself, one line each.
  r->store_ = store::Store::open(std::move(sp), status, report);
  r->disabled_ = !status.is_ok();
  r->open_status_ = status.code;
  const std::size_t cases = std::max<std::size_t>(params.store.max_cases_per_evaluation, 1);
  r->updates_.resize(cases);
  r->removed_.resize(cases);
  return r;
}

std::size_t GameRecorder::load(controller::Controller& controller) {
  if (disabled_ || !store_) {
    return 0;
  }
  const cbr::CaseBase& base = controller.case_base();
  std::vector<cbr::Case> arena(base.capacity() - base.size());
  std::size_t count = 0;
  std::size_t total = 0;
  const store::Status s = store_->load_cases(0, arena, count, total);
  if (!s.is_ok()) {
    spdlog::error("store: cannot load the case base: {}; starting with an empty one", s.message);
    return 0;
  }
  std::size_t loaded = 0;
  for (std::size_t i = 0; i < count; ++i) {
    if (controller.load_case(arena[i]) == cbr::LoadStatus::kOk) {
      ++loaded;
    }
  }
  // The controller's game ids continue after the stored games (the store's next free id).
  const store::GameId next = store_->reserve_game_id();
  controller.game().set_next_game_id(static_cast<std::uint32_t>(next));
  spdlog::info("store: {}: {} cases loaded, next game {}", params_.store.database.path, loaded, next);
  if (total > count || loaded < count) {
    spdlog::warn("store: {} of {} stored cases did not fit or were refused by the case base (capacity {})",
                 total - loaded, total, base.capacity());
  }
  return loaded;
}

void GameRecorder::start() {
  if (store_) {
    store_->start();
  }
}

void GameRecorder::count(store::SubmitResult r) {
  if (r != store::SubmitResult::kQueued) {
    ++counters_.refused;
  }
}

std::int32_t GameRecorder::game_ms(core::TimePoint t) const {
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(t - game_start_).count();
  return static_cast<std::int32_t>(std::clamp<std::int64_t>(ms, 0, INT32_MAX));
}

void GameRecorder::record(const controller::Inputs& in, const controller::Outputs& out) {
  if (!store_) {
    return;  // closed
  }
  const auto game_ends_after = [&out](std::size_t i) {
    for (std::size_t j = i + 1; j < out.events.size(); ++j) {
      if (out.events[j].kind == game::EventKind::kGameEnded) {
        return true;
      }
    }
    return false;
  };
  // The changes go with the tick's period end; without one (the core's carry-over) they are stored apart.
  std::span<const cbr::CaseChange> changes = out.case_changes;
  for (std::size_t i = 0; i < out.events.size(); ++i) {
    const game::GameEvent& e = out.events[i];
    switch (e.kind) {
      case game::EventKind::kGameStarted:
        on_game_started(e);
        break;
      case game::EventKind::kPeriodEnded:
        on_period_ended(e, changes, in_game_ && game_ends_after(i));
        changes = {};
        break;
      case game::EventKind::kGameEnded:
        on_game_ended(e, e.result);
        break;
      default:
        break;
    }
  }
  submit_apart(changes, in.now);
  sample_path(in, out);
}

void GameRecorder::on_game_started(const game::GameEvent& e) {
  if (in_game_) {
    // A start without the previous end (the controller never does this): close the old one first.
    on_game_ended(e, game::Result::kAbandoned);
  }
  in_game_ = true;
  game_start_ = e.time;
  next_path_ = e.time;
  periods_ = 0;
  path_count_ = 0;
  game_ = store::StoredGame{};
  game_.id = e.game_id;
  game_.player = e.player;
  game_.start_wall_ns = wall_ns(e.time);
  game_.psi_start = e.psi;
  last_psi_ = e.psi;
  ++counters_.games_started;
  count(store_->submit_game_start(game_));
}

SplitChanges split_case_changes(std::span<const cbr::CaseChange> changes,
                                std::span<store::CaseUpdate> updates, std::span<cbr::CaseId> removed,
                                std::int64_t wall_ns) {
  SplitChanges d;
  for (const cbr::CaseChange& change : changes) {
    if (change.kind == cbr::CaseChange::Kind::kUpsert) {
      if (d.updates < updates.size()) {
        updates[d.updates++] = store::CaseUpdate{change.value, wall_ns};
      }
    } else if (d.removed < removed.size()) {
      removed[d.removed++] = change.value.id;
    }
  }
  return d;
}

SplitChanges GameRecorder::take_changes(std::span<const cbr::CaseChange> changes, core::TimePoint t) {
  // Each change goes to one of the two buffers, so a head of their size always fits. The rest first: the
  // head may be held in the buffers until the game's end in this tick. Their order does not matter to
  // the store: one hand-out never names a case twice.
  const std::size_t head = std::min(changes.size(), updates_.size());
  submit_apart(changes.subspan(head), t);
  const SplitChanges d = split_case_changes(changes.first(head), updates_, removed_, wall_ns(t));
  counters_.case_updates += d.updates;
  return d;
}

void GameRecorder::submit_apart(std::span<const cbr::CaseChange> changes, core::TimePoint t) {
  for (std::size_t i = 0; i < changes.size(); i += updates_.size()) {
    const std::span<const cbr::CaseChange> chunk =
        changes.subspan(i, std::min(updates_.size(), changes.size() - i));
    const SplitChanges d = split_case_changes(chunk, updates_, removed_, wall_ns(t));
    counters_.case_updates += d.updates;
    counters_.cases_apart += chunk.size();
    // Game 0: the cases alone, in a transaction of their own (no PSI sample).
    count(store_->submit_evaluation(0, store::PsiSample{},
                                    std::span<const store::CaseUpdate>(updates_.data(), d.updates),
                                    std::span<const cbr::CaseId>(removed_.data(), d.removed)));
  }
}

void GameRecorder::on_period_ended(const game::GameEvent& e, std::span<const cbr::CaseChange> changes,
                                   bool game_ends_now) {
  const SplitChanges d = take_changes(changes, e.time);
  const store::GameId id = in_game_ ? game_.id : e.game_id;
  const store::PsiSample psi{e.period > 0 ? e.period - 1 : 0, in_game_ ? game_ms(e.time) : 0, e.psi};
  periods_ = std::max(periods_, e.period);
  last_psi_ = e.psi;
  ++counters_.evaluations;
  if (game_ends_now) {
    period_held_ = true;  // on_game_ended() submits it with the result, in this tick
    held_psi_ = psi;
    held_ = d;
    return;
  }
  count(store_->submit_evaluation(id, psi, std::span<const store::CaseUpdate>(updates_.data(), d.updates),
                                  std::span<const cbr::CaseId>(removed_.data(), d.removed)));
}

void GameRecorder::on_game_ended(const game::GameEvent& e, game::Result result) {
  if (!in_game_) {
    return;
  }
  flush_path();
  game_.end_wall_ns = wall_ns(e.time);
  game_.duration_ns = core::to_ns(e.time) - core::to_ns(game_start_);
  game_.result = stored_result(result);
  game_.evaluation_periods = e.kind == game::EventKind::kGameEnded ? e.count : periods_;
  game_.psi_end = e.psi;
  in_game_ = false;
  ++counters_.games_ended;
  if (period_held_) {
    period_held_ = false;
    count(store_->submit_game_end(game_, held_psi_,
                                  std::span<const store::CaseUpdate>(updates_.data(), held_.updates),
                                  std::span<const cbr::CaseId>(removed_.data(), held_.removed)));
    return;
  }
  count(store_->submit_game_end(game_));
}

void GameRecorder::sample_path(const controller::Inputs& in, const controller::Outputs& out) {
  if (!in_game_ || in.now < next_path_) {
    return;
  }
  next_path_ = in.now + params_.path_interval;
  store::PathSample& s = path_[path_count_++];
  s = store::PathSample{};
  s.t_ms = game_ms(in.now);
  if (out.telemetry.person_present) {
    s.person_x = static_cast<float>(out.telemetry.person_odometry.x);
    s.person_y = static_cast<float>(out.telemetry.person_odometry.y);
  }
  s.robot_x = static_cast<float>(in.odometry.position.x);
  s.robot_y = static_cast<float>(in.odometry.position.y);
  s.robot_heading = static_cast<float>(in.odometry.heading);
  ++counters_.path_samples;
  if (path_count_ == path_.size()) {
    flush_path();
  }
}

void GameRecorder::flush_path() {
  if (path_count_ > 0) {
    count(store_->submit_path(game_.id, std::span<const store::PathSample>(path_.data(), path_count_)));
    path_count_ = 0;
  }
}

bool GameRecorder::close(core::TimePoint now, controller::Controller& controller) {
  if (!store_) {
    return true;
  }
  if (in_game_) {
    game::GameEvent end;
    end.kind = game::EventKind::kStateChanged;  // not a controller game end: periods come from the count
    end.time = now;
    end.psi = last_psi_;
    on_game_ended(end, game::Result::kAbandoned);
  }
  // Cases made since the last period end (a game cut short) are kept too, in transactions of their own.
  for (std::span<const cbr::CaseChange> rest = controller.export_remaining_case_changes(); !rest.empty();
       rest = controller.export_remaining_case_changes()) {
    submit_apart(rest, now);
  }
  bool drained = true;
  if (!disabled_) {
    store_->start();  // a store never started still commits what was queued
    drained = store_->wait_idle(params_.close_timeout);
    if (!drained) {
      spdlog::error("store: the writer did not commit everything within {} ms; the rest is lost",
                    params_.close_timeout.count());
    }
  }
  const store::StoreCounters c = store_->counters();
  spdlog::info("store: closed: {} games durable, {} events lost, {} refused", c.games_durable, c.events_lost,
               counters_.refused);
  {
    const std::lock_guard lock(copy_mutex_);  // a copy under way finishes first
    store_.reset();                           // joins the writer after the queue is empty
  }
  return drained;
}

store::Status GameRecorder::write_copy(const std::string& dest, std::chrono::milliseconds timeout) {
  const std::lock_guard lock(copy_mutex_);
  if (!store_ || disabled_) {
    return store::Status::error(store::StatusCode::kDisabled, "no copy: the service has no store open");
  }
  return store_->write_copy(dest, timeout);
}

store::StoreCounters GameRecorder::store_counters() const {
  return store_ ? store_->counters() : store::StoreCounters{};
}

const char* GameRecorder::health() const {
  if (disabled_) {
    return "disabled";
  }
  // Anything the store did not keep since the start: a line that says "ok" must mean nothing was lost.
  const store::StoreCounters c = store_counters();
  const bool lost = c.events_lost > 0 || c.queue_full > 0 || c.cases_dropped > 0 ||
                    c.path_samples_dropped > 0 || counters_.refused > 0;
  return lost ? "degraded" : "ok";
}

void GameRecorder::log_health() const {
  const store::StoreCounters c = store_counters();
  spdlog::info(
      "store: {} games_started={} games_durable={} evaluations={} case_updates={} path_samples={} refused={} "
      "queue_full={} commit_failures={} events_lost={} cases_dropped={} path_dropped={} bytes_written={}",
      health(), counters_.games_started, c.games_durable, counters_.evaluations, counters_.case_updates,
      counters_.path_samples, counters_.refused, c.queue_full, c.commit_failures, c.events_lost,
      c.cases_dropped, c.path_samples_dropped, c.bytes_written);
}

}  // namespace robogame::app
