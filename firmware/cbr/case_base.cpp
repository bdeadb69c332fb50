#include "firmware/cbr/case_base.hpp"

#include <algorithm>
#include <cmath>

#include "firmware/core/angles.hpp"

namespace robogame::cbr {

namespace {

// Cell indices are clamped so that far-away (but finite) positions stay in integer range; they then share
// the border cells, which costs speed only, never correctness.
constexpr double kMaxCellIndex = 1.0e6;

std::int32_t clamp_cell(double v) {
  return static_cast<std::int32_t>(std::clamp(std::floor(v), -kMaxCellIndex, kMaxCellIndex));
}

bool finite3(float a, float b, float c) {
  return std::isfinite(a) && std::isfinite(b) && std::isfinite(c);
}

}  // namespace

float updated_psi(float psi, Outcome outcome, int learning_rate) {
  const double rate = static_cast<double>(std::clamp(learning_rate, 0, 100)) / 100.0;
  const double target = outcome == Outcome::kPositive ? 1.0 : 0.0;
  const double p = static_cast<double>(psi);
  return static_cast<float>(std::clamp(p + rate * (target - p), 0.0, 1.0));
}

CaseBase::CaseBase(const CbrParams& params, const Storage& storage)
    : params_(params),
      cases_(storage.cases),
      index_(storage.index),
      index_mask_(storage.index_size - 1),
      visit_epoch_(storage.visit_epoch),
      dirty_(storage.dirty),
      dirty_slots_(storage.dirty_slots),
      visited_slots_(storage.visited_slots),
      removed_ids_(storage.removed_ids),
      removed_capacity_(storage.removed_capacity),
      capacity_(storage.capacity) {
  // Degenerate radii would make every cell infinite or empty: fall back to small positive values.
  if (!(params_.position_radius_m > 1e-3)) {
    params_.position_radius_m = 1e-3;
  }
  if (!(params_.heading_radius_rad > 1e-3)) {
    params_.heading_radius_rad = 1e-3;
  }
  if (params_.eviction_sample == 0) {
    params_.eviction_sample = 1;
  }
  inv_block_size_ = 1.0 / (2.0 * params_.position_radius_m);
  // Heading bins at least 2 r_heading wide, so the window [h - r, h + r] touches one or two of them.
  heading_bins_ =
      std::max<std::int32_t>(1, static_cast<std::int32_t>(std::min(
                                    std::floor(core::kTwoPi / (2.0 * params_.heading_radius_rad)), 4096.0)));
  inv_heading_bin_width_ = static_cast<double>(heading_bins_) / core::kTwoPi;
}

void CaseBase::initialise() {
  std::fill(index_, index_ + index_mask_ + 1, IndexEntry{0U, kNoSlot, 0.0F, 0.0F, 0.0F});
  std::fill(visit_epoch_, visit_epoch_ + capacity_, 0U);
  std::fill(dirty_, dirty_ + capacity_, std::uint8_t{0});
  size_ = 0;
  dirty_count_ = 0;
  dirty_cursor_ = 0;
  removed_count_ = 0;
  visited_count_ = 0;
  epoch_ = 1;
  evict_cursor_ = 0;
  psi_sum_ = 0.0;
  full_export_needed_ = false;
}

void CaseBase::clear() {
  // Everything that was exported must disappear from the store too.
  for (std::size_t i = 0; i < size_; ++i) {
    if (removed_count_ < removed_capacity_) {
      removed_ids_[removed_count_++] = cases_[i].id;
    } else {
      full_export_needed_ = true;
      ++counters_.removals_dropped;
    }
  }
  const std::size_t removed = removed_count_;
  const bool resync = full_export_needed_;
  initialise();
  removed_count_ = removed;
  full_export_needed_ = resync;
}

double CaseBase::mean_psi() const {
  return size_ == 0 ? 0.5 : psi_sum_ / static_cast<double>(size_);
}

std::int32_t CaseBase::block_of(double v) const {
  return clamp_cell(v * inv_block_size_);
}

std::int32_t CaseBase::heading_bin_of(double wrapped_heading) const {
  const auto b =
      static_cast<std::int32_t>(std::floor((wrapped_heading + core::kPi) * inv_heading_bin_width_));
  return std::clamp(b, 0, heading_bins_ - 1);
}

std::uint64_t CaseBase::key_hash(PlayerId player, std::int32_t bx, std::int32_t by, std::int32_t hb) {
  std::uint64_t h = static_cast<std::uint64_t>(player) * 0x9E3779B97F4A7C15ULL;
  h ^= static_cast<std::uint64_t>(static_cast<std::uint32_t>(bx)) * 0xC2B2AE3D27D4EB4FULL;
  h ^= static_cast<std::uint64_t>(static_cast<std::uint32_t>(by)) * 0x165667B19E3779F9ULL;
  h ^= static_cast<std::uint64_t>(static_cast<std::uint32_t>(hb)) * 0x27D4EB2F165667C5ULL;
  h ^= h >> 31;
  h *= 0x94D049BB133111EBULL;
  h ^= h >> 29;
  return h;
}

std::uint64_t CaseBase::case_hash(const Case& c) const {
  return key_hash(c.player, block_of(static_cast<double>(c.x)), block_of(static_cast<double>(c.y)),
                  heading_bin_of(static_cast<double>(c.heading)));
}

void CaseBase::link(std::uint32_t slot) {
  const Case& c = cases_[slot];
  const std::uint64_t h = case_hash(c);
  std::size_t i = static_cast<std::size_t>(h) & index_mask_;
  while (index_[i].slot != kNoSlot) {
    i = (i + 1) & index_mask_;  // the table is at most half full: an empty entry is near
  }
  index_[i] = {c.player, slot, c.x, c.y, c.heading};
}

void CaseBase::unlink(std::uint32_t slot) {
  const Case& c = cases_[slot];
  const std::uint64_t h = case_hash(c);
  std::size_t hole = static_cast<std::size_t>(h) & index_mask_;
  while (index_[hole].slot != slot) {
    if (index_[hole].slot == kNoSlot) {
      return;  // not indexed (cannot happen for a stored case)
    }
    hole = (hole + 1) & index_mask_;
  }
  // Backward-shift deletion: move later entries of the run into the hole when their home does not lie
  // cyclically in (hole, j], so that every entry stays reachable from its home without tombstones.
  std::size_t j = hole;
  for (;;) {
    j = (j + 1) & index_mask_;
    const IndexEntry& e = index_[j];
    if (e.slot == kNoSlot) {
      break;
    }
    const std::size_t home = static_cast<std::size_t>(case_hash(cases_[e.slot])) & index_mask_;
    const std::size_t dist_home = (j - home) & index_mask_;
    const std::size_t dist_hole = (j - hole) & index_mask_;
    if (dist_home >= dist_hole) {
      index_[hole] = e;
      hole = j;
    }
  }
  index_[hole] = IndexEntry{0U, kNoSlot, 0.0F, 0.0F, 0.0F};
}

std::int32_t CaseBase::nearest_slot(const Observation& obs) const {
  if (!finite3(obs.x, obs.y, obs.heading)) {
    return -1;
  }
  const double rp = params_.position_radius_m;
  const double ox = static_cast<double>(obs.x);
  const double oy = static_cast<double>(obs.y);
  // The blocks that the square [x - r, x + r] x [y - r, y + r] touches: two in each direction (one when
  // the square's edge falls exactly on a border; three only through rounding, kept for completeness).
  const std::int32_t bx0 = block_of(ox - rp);
  const std::int32_t bx1 = std::min(block_of(ox + rp), bx0 + 2);
  const std::int32_t by0 = block_of(oy - rp);
  const std::int32_t by1 = std::min(block_of(oy + rp), by0 + 2);
  const double obs_h = core::wrap_angle(static_cast<double>(obs.heading));
  // The heading bins that the window [h - r_h, h + r_h] touches, going forward from its start (wrapping):
  // one or two, three only when rounding puts the window's ends just outside a bin exactly 2 r_h wide.
  std::int32_t bins[3] = {heading_bin_of(core::wrap_angle(obs_h - params_.heading_radius_rad)), 0, 0};
  const std::int32_t last_bin = heading_bin_of(core::wrap_angle(obs_h + params_.heading_radius_rad));
  int bin_count = 1;
  while (bins[bin_count - 1] != last_bin && bin_count < 3) {
    bins[bin_count] = (bins[bin_count - 1] + 1) % heading_bins_;
    ++bin_count;
  }
  std::uint64_t hashes[27];
  int probes = 0;
  for (std::int32_t bx = bx0; bx <= bx1; ++bx) {
    for (std::int32_t by = by0; by <= by1; ++by) {
      for (int b = 0; b < bin_count; ++b) {
        hashes[probes] = key_hash(obs.player, bx, by, bins[b]);
        // Ask for all runs at once: they are independent, so their cache misses overlap.
        __builtin_prefetch(&index_[static_cast<std::size_t>(hashes[probes]) & index_mask_]);
        ++probes;
      }
    }
  }
  const double inv_rp2 = 1.0 / (rp * rp);
  const double inv_rh2 = 1.0 / (params_.heading_radius_rad * params_.heading_radius_rad);
  double best = 1.0;  // the threshold: d^2 <= 1 matches
  std::int32_t best_slot = -1;
  for (int k = 0; k < probes; ++k) {
    for (std::size_t i = static_cast<std::size_t>(hashes[k]) & index_mask_; index_[i].slot != kNoSlot;
         i = (i + 1) & index_mask_) {
      const IndexEntry& e = index_[i];
      if (e.player != obs.player) {
        continue;  // another player's case in the same run
      }
      const double ddx = static_cast<double>(e.x - obs.x);
      const double ddy = static_cast<double>(e.y - obs.y);
      const double p2 = (ddx * ddx + ddy * ddy) * inv_rp2;
      if (p2 > best) {
        continue;
      }
      // Both headings are in [-pi, pi), so one correction wraps the difference.
      double dh = obs_h - static_cast<double>(e.heading);
      if (dh >= core::kPi) {
        dh -= core::kTwoPi;
      } else if (dh < -core::kPi) {
        dh += core::kTwoPi;
      }
      const double d2 = p2 + dh * dh * inv_rh2;
      // Ties go to the lower slot so the result does not depend on the order in the table.
      const auto s = static_cast<std::int32_t>(e.slot);
      if (d2 < best || (d2 == best && (best_slot < 0 || s < best_slot))) {
        best = d2;
        best_slot = s;
      }
    }
  }
  return best_slot;
}

const Case* CaseBase::nearest(const Observation& obs) const {
  const std::int32_t s = nearest_slot(obs);
  return s < 0 ? nullptr : &cases_[s];
}

void CaseBase::mark_dirty(std::uint32_t slot) {
  if (dirty_[slot] == 0U) {
    dirty_[slot] = 1U;
    dirty_slots_[dirty_count_++] = slot;  // each slot at most once, so at most capacity_ entries
  }
}

std::int32_t CaseBase::pick_eviction_victim() {
  std::int32_t victim = -1;
  const std::size_t sample = std::min<std::size_t>(params_.eviction_sample, size_);
  for (std::size_t k = 0; k < sample; ++k) {
    const std::size_t s = evict_cursor_;
    evict_cursor_ = (evict_cursor_ + 1) % size_;
    if (visit_epoch_[s] == epoch_) {
      continue;  // in use in this period: its update is still due
    }
    if (victim < 0) {
      victim = static_cast<std::int32_t>(s);
      continue;
    }
    const Case& a = cases_[s];
    const Case& b = cases_[victim];
    if (a.visits < b.visits || (a.visits == b.visits && a.updated_ns < b.updated_ns)) {
      victim = static_cast<std::int32_t>(s);
    }
  }
  return victim;
}

Match CaseBase::observe(const Observation& obs, float psi_for_new, core::TimePoint now) {
  ++counters_.lookups;
  Match m;
  if (!finite3(obs.x, obs.y, obs.heading)) {
    ++counters_.rejected_inputs;
    return m;
  }
  std::int32_t slot = nearest_slot(obs);
  if (slot >= 0) {
    ++counters_.matched;
  } else {
    std::uint32_t s = 0;
    if (size_ < capacity_) {
      s = static_cast<std::uint32_t>(size_++);
    } else {
      const std::int32_t victim = pick_eviction_victim();
      if (victim < 0) {
        ++counters_.refused_full;
        return m;
      }
      s = static_cast<std::uint32_t>(victim);
      unlink(s);
      psi_sum_ -= static_cast<double>(cases_[s].psi);
      if (removed_count_ < removed_capacity_) {
        removed_ids_[removed_count_++] = cases_[s].id;
      } else {
        full_export_needed_ = true;
        ++counters_.removals_dropped;
      }
      ++counters_.evicted;
      m.evicted = true;
    }
    Case& c = cases_[s];
    c = Case{};
    c.id = next_id_++;
    c.player = obs.player;
    c.x = obs.x;
    c.y = obs.y;
    c.heading = static_cast<float>(core::wrap_angle(static_cast<double>(obs.heading)));
    c.psi = std::isfinite(psi_for_new) ? std::clamp(psi_for_new, 0.0F, 1.0F) : 0.5F;
    c.visits = 0;
    c.updated_ns = core::to_ns(now);
    psi_sum_ += static_cast<double>(c.psi);
    link(s);
    mark_dirty(s);
    ++counters_.created;
    m.created = true;
    slot = static_cast<std::int32_t>(s);
  }
  const auto us = static_cast<std::uint32_t>(slot);
  if (visit_epoch_[us] != epoch_) {
    visit_epoch_[us] = epoch_;
    visited_slots_[visited_count_++] = us;
  }
  m.ok = true;
  m.slot = us;
  m.id = cases_[us].id;
  m.psi = cases_[us].psi;
  return m;
}

void CaseBase::begin_period() {
  visited_count_ = 0;
  ++epoch_;
  if (epoch_ == 0U) {
    // Wrapped after 2^32 periods: old marks could collide, so clear them (once in a lifetime).
    std::fill(visit_epoch_, visit_epoch_ + capacity_, 0U);
    epoch_ = 1;
  }
}

std::size_t CaseBase::end_period(Outcome outcome, int learning_rate, core::TimePoint now) {
  const std::size_t n = visited_count_;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t s = visited_slots_[i];
    Case& c = cases_[s];
    const float before = c.psi;
    c.psi = updated_psi(before, outcome, learning_rate);
    psi_sum_ += static_cast<double>(c.psi) - static_cast<double>(before);
    ++c.visits;
    c.updated_ns = core::to_ns(now);
    mark_dirty(s);
  }
  begin_period();
  return n;
}

std::size_t CaseBase::end_period_shift(float delta, core::TimePoint now) {
  const std::size_t n = visited_count_;
  const float shift = std::isfinite(delta) ? delta : 0.0F;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t s = visited_slots_[i];
    Case& c = cases_[s];
    const float before = c.psi;
    c.psi = std::clamp(before + shift, 0.0F, 1.0F);
    psi_sum_ += static_cast<double>(c.psi) - static_cast<double>(before);
    ++c.visits;
    c.updated_ns = core::to_ns(now);
    mark_dirty(s);
  }
  begin_period();
  return n;
}

std::size_t CaseBase::discard_period() {
  const std::size_t n = visited_count_;
  begin_period();
  return n;
}

LoadStatus CaseBase::load(const Case& c) {
  LoadStatus status = LoadStatus::kOk;
  if (c.id == 0) {
    status = LoadStatus::kInvalidId;
  } else if (!finite3(c.x, c.y, c.heading)) {
    status = LoadStatus::kNotFinite;
  } else if (!(c.psi >= 0.0F && c.psi <= 1.0F)) {
    status = LoadStatus::kPsiOutOfRange;
  } else if (full()) {
    status = LoadStatus::kFull;
  }
  if (status != LoadStatus::kOk) {
    ++counters_.rejected_loads;
    return status;
  }
  const auto s = static_cast<std::uint32_t>(size_++);
  cases_[s] = c;
  cases_[s].heading = static_cast<float>(core::wrap_angle(static_cast<double>(c.heading)));
  visit_epoch_[s] = 0;
  dirty_[s] = 0;
  psi_sum_ += static_cast<double>(c.psi);
  link(s);
  if (c.id >= next_id_) {
    next_id_ = c.id + 1;
  }
  return status;
}

std::size_t CaseBase::pending_changes() const {
  return removed_count_ + (dirty_count_ - dirty_cursor_);
}

std::size_t CaseBase::export_changes(std::span<CaseChange> out) {
  std::size_t written = 0;
  // Removals first: a slot reused after an eviction then appears as the removal of the old id followed by
  // the upsert of the new one. Removals are taken from the back; their order does not matter to the store.
  while (written < out.size() && removed_count_ > 0) {
    CaseChange& ch = out[written++];
    ch.kind = CaseChange::Kind::kRemove;
    ch.value = Case{};
    ch.value.id = removed_ids_[--removed_count_];
  }
  while (written < out.size() && dirty_cursor_ < dirty_count_) {
    const std::uint32_t s = dirty_slots_[dirty_cursor_++];
    dirty_[s] = 0;
    CaseChange& ch = out[written++];
    ch.kind = CaseChange::Kind::kUpsert;
    ch.value = cases_[s];
  }
  // Keep the unexported rest at the front, so that a slot exported and changed again is listed at most
  // once and the list never exceeds the capacity.
  std::copy(dirty_slots_ + dirty_cursor_, dirty_slots_ + dirty_count_, dirty_slots_);
  dirty_count_ -= dirty_cursor_;
  dirty_cursor_ = 0;
  return written;
}

void CaseBase::mark_all_exported() {
  for (std::size_t i = dirty_cursor_; i < dirty_count_; ++i) {
    dirty_[dirty_slots_[i]] = 0;
  }
  dirty_count_ = 0;
  dirty_cursor_ = 0;
  removed_count_ = 0;
  full_export_needed_ = false;
}

}  // namespace robogame::cbr
