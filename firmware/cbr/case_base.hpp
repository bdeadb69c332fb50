#pragma once
// The case base: fixed-capacity store of cases with a spatial index, nearest-case retrieval and the PSI
// update rule. See docs/game.md for the parameters and the full-base policy.
//
// Storage is owned by CaseBaseStorage<N> (static or allocated once at start-up); everything else takes a
// CaseBase&, so code is not templated on the capacity. After construction nothing allocates.
//
// Index: an open-addressing hash table (linear probing) with one entry per case, keyed by (player, block,
// heading bin): a block is a square of 2 r_pos x 2 r_pos, a heading bin at least 2 r_heading wide. Each
// entry carries the case's player, x, y and heading, so the distance test reads only the index, never the
// case array. A match needs |dx|, |dy| <= r_pos and |dheading| <= r_heading, so the 2 x 2 blocks and the
// two heading bins around the query hold every possible match: eight keys. The entries of one key lie
// between its home slot and the next empty slot, contiguous in memory, so a query reads eight short runs,
// all requested at once, whatever the number of cases. Because a new case is only created when no case
// lies within the threshold, the number of cases per key is bounded by a packing limit, so the work per
// query does not grow with the total number of cases (loaded cases may crowd a key: slower, still exact).

#include <cstddef>
#include <cstdint>
#include <span>

#include "firmware/cbr/case.hpp"
#include "firmware/core/time.hpp"

namespace robogame::cbr {

struct CbrParams {
  // Weighted distance d^2 = (dx^2 + dy^2) / position_radius^2 + dheading^2 / heading_radius^2 (heading
  // difference wrapped to [-pi, pi]); a case matches when d <= 1. Equivalent to weights 1/r and threshold 1.
  double position_radius_m = 0.4;
  double heading_radius_rad = 0.5235987755982988;  // 30 degrees
  // Full-base eviction: how many slots (from a rotating cursor) are examined to find the least useful case.
  std::uint32_t eviction_sample = 32;
};

// Result of one evaluation period: T = 1 (ball returned in time) or T = 0 (period expired).
enum class Outcome : std::uint8_t { kNegative = 0, kPositive = 1 };

// The person as seen from the robot at one tick, in the robot frame.
struct Observation {
  PlayerId player = 0;
  float x = 0.0F;
  float y = 0.0F;
  float heading = 0.0F;  // person's heading relative to the robot's, any value (wrapped internally)
};

struct Match {
  bool ok = false;       // false: observation not finite, or base full and nothing evictable
  bool created = false;  // a new case was made for this observation
  bool evicted = false;  // making it evicted the least useful sampled case
  std::uint32_t slot = 0;
  CaseId id = 0;
  float psi = 0.5F;
};

struct CaseChange {
  enum class Kind : std::uint8_t { kUpsert, kRemove };
  Kind kind = Kind::kUpsert;
  Case value;  // for kRemove only value.id is meaningful
};

enum class LoadStatus : std::uint8_t { kOk, kFull, kInvalidId, kNotFinite, kPsiOutOfRange };

struct CaseBaseCounters {
  std::uint64_t lookups = 0;
  std::uint64_t matched = 0;
  std::uint64_t created = 0;
  std::uint64_t evicted = 0;
  std::uint64_t refused_full = 0;      // a new case was needed but every sampled slot was in use this period
  std::uint64_t rejected_inputs = 0;   // non-finite observations
  std::uint64_t rejected_loads = 0;    // load() refused a case
  std::uint64_t removals_dropped = 0;  // the removal list overflowed: a full export is needed
};

// The update rule of facts.md section 1: psi + (L/100)(T - psi), clamped to [0, 1]; L is clamped to 0..100.
// Returns the new value; never fails.
float updated_psi(float psi, Outcome outcome, int learning_rate);

// One entry of the index: a case's player and key fields, so the distance test reads nothing else. slot
// == kNoSlot marks an empty entry. 20 bytes, so about three entries per cache line.
inline constexpr std::uint32_t kNoSlot = 0xFFFFFFFFU;
struct IndexEntry {
  PlayerId player;
  std::uint32_t slot;
  float x;
  float y;
  float heading;
};

class CaseBase {
 public:
  CaseBase(const CaseBase&) = delete;
  CaseBase& operator=(const CaseBase&) = delete;

  std::size_t size() const { return size_; }
  std::size_t capacity() const { return capacity_; }
  bool full() const { return size_ == capacity_; }
  const CbrParams& params() const { return params_; }
  const CaseBaseCounters& counters() const { return counters_; }

  // All cases, in slot order (not id order). Slot indices stay valid until an eviction reuses one.
  std::span<const Case> cases() const { return {cases_, size_}; }

  // Mean PSI over all cases, kept incrementally (the paper's figure 8). Returns 0.5 for an empty base.
  double mean_psi() const;

  // Nearest case of the same player within the threshold. Returns nullptr when there is none or the
  // observation is not finite. Does not change anything.
  const Case* nearest(const Observation& obs) const;

  // One tick of retrieval during an evaluation period: finds the nearest case or creates one with
  // psi_for_new, and marks it visited in the current period. When the base is full the least useful sampled
  // case not visited in this period is evicted. Returns the match; ok = false when the observation is not
  // finite or nothing could be evicted (counted; nothing changes).
  Match observe(const Observation& obs, float psi_for_new, core::TimePoint now);

  // Starts a new evaluation period: forgets which cases were visited.
  void begin_period();
  // Ends the period: applies the update rule with the outcome to every case visited since begin_period(),
  // increments their visit count, stamps them with now and marks them changed. Returns how many cases
  // were updated. The visited set is then empty.
  std::size_t end_period(Outcome outcome, int learning_rate, core::TimePoint now);
  // Ends the period as end_period does, but moves every visited case's PSI by `delta` (the result clamped
  // to [0, 1]) instead of by the update rule: the second PSI rule of the game (docs/game.md). Returns how
  // many cases were updated.
  std::size_t end_period_shift(float delta, core::TimePoint now);
  // Ends the period without an outcome (game abandoned): nothing is updated. Returns the number discarded.
  std::size_t discard_period();
  std::size_t visited_count() const { return visited_count_; }

  // Loads one persisted case (start-up). It is not marked changed. Returns kOk, or why it was refused
  // (id 0, non-finite fields, psi outside [0, 1], base full); a refused case leaves the base unchanged.
  // Ids are assumed unique (the store's primary key); new cases get ids above the largest loaded one.
  LoadStatus load(const Case& c);

  // Moves up to out.size() pending changes into out, removals first, oldest first. Returns how many were
  // written; call again until it returns 0. Never fails. A removal may name a case that was never exported
  // (created and evicted between two exports): the store ignores unknown ids.
  std::size_t export_changes(std::span<CaseChange> out);
  std::size_t pending_changes() const;
  // True when removals were dropped (list overflow): the store must replace its copy with cases() and
  // then call mark_all_exported().
  bool needs_full_export() const { return full_export_needed_; }
  void mark_all_exported();

  // Empties the base (ids keep increasing). Never fails.
  void clear();

 protected:
  struct Storage {
    Case* cases;
    IndexEntry* index;
    std::size_t index_size;  // power of two, at least twice the capacity
    std::uint32_t* visit_epoch;
    std::uint8_t* dirty;
    std::uint32_t* dirty_slots;
    std::uint32_t* visited_slots;
    CaseId* removed_ids;
    std::size_t removed_capacity;
    std::size_t capacity;
  };
  CaseBase(const CbrParams& params, const Storage& storage);
  ~CaseBase() = default;
  // Puts the storage into the empty state; called by the owner once its arrays exist.
  void initialise();

 private:
  static constexpr std::uint32_t kNone = 0xFFFFFFFFU;

  std::int32_t block_of(double v) const;
  std::int32_t heading_bin_of(double wrapped_heading) const;
  static std::uint64_t key_hash(PlayerId player, std::int32_t bx, std::int32_t by, std::int32_t hb);
  std::uint64_t case_hash(const Case& c) const;
  std::int32_t nearest_slot(const Observation& obs) const;
  void link(std::uint32_t slot);
  void unlink(std::uint32_t slot);
  void mark_dirty(std::uint32_t slot);
  std::int32_t pick_eviction_victim();

  CbrParams params_;
  Case* cases_;
  IndexEntry* index_;
  std::size_t index_mask_;
  std::uint32_t* visit_epoch_;
  std::uint8_t* dirty_;
  std::uint32_t* dirty_slots_;
  std::uint32_t* visited_slots_;
  CaseId* removed_ids_;
  std::size_t removed_capacity_;
  std::size_t capacity_;

  double inv_block_size_;
  std::int32_t heading_bins_;
  double inv_heading_bin_width_;

  std::size_t size_ = 0;
  std::size_t dirty_count_ = 0;
  std::size_t dirty_cursor_ = 0;
  std::size_t removed_count_ = 0;
  std::size_t visited_count_ = 0;
  std::uint32_t epoch_ = 1;
  std::size_t evict_cursor_ = 0;
  CaseId next_id_ = 1;
  double psi_sum_ = 0.0;
  bool full_export_needed_ = false;
  CaseBaseCounters counters_;
};

// Index entries: the smallest power of two >= max(2 N, 64), so the table is at most half full and the
// runs of linear probing stay short.
constexpr std::size_t case_base_index_size(std::size_t n) {
  std::size_t b = 64;
  while (b < 2 * n) {
    b *= 2;
  }
  return b;
}

// Owns the storage for N cases. About 85 bytes per case: keep it static or allocate it once at start-up
// (100 000 cases is about 8.5 MB, too large for a stack).
template <std::size_t N, std::size_t RemovedCapacity = 1024>
class CaseBaseStorage : public CaseBase {
  static_assert(N > 0 && N < 0x7FFFFFFFU, "case base capacity out of range");

 public:
  static constexpr std::size_t kCapacity = N;
  explicit CaseBaseStorage(const CbrParams& params = CbrParams{})
      : CaseBase(params, Storage{cases_, index_, kIndexSize, epochs_, dirty_, dirty_slots_, visited_,
                                 removed_, RemovedCapacity, N}) {
    initialise();
  }

 private:
  static constexpr std::size_t kIndexSize = case_base_index_size(N);
  // The CaseBase constructor runs before these exist and only keeps pointers; initialise() above fills them.
  Case cases_[N];
  IndexEntry index_[kIndexSize];
  std::uint32_t epochs_[N];
  std::uint8_t dirty_[N];
  std::uint32_t dirty_slots_[N];
  std::uint32_t visited_[N];
  CaseId removed_[RemovedCapacity];
};

// The default capacity of the service.
inline constexpr std::size_t kDefaultCaseCapacity = 10000;
using DefaultCaseBase = CaseBaseStorage<kDefaultCaseCapacity>;

}  // namespace robogame::cbr
