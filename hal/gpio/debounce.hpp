#pragma once
// Software debounce for one switch (libgpiod 1.6 has no kernel debounce), plus the switch's health. Pure:
// edges and time come in, nothing is read here.
//
// A new level counts once the input has been stable (no edge) for `debounce`; the level is then re-read from
// the line (the caller passes it to update()), because bounce can make edge types lie. Invariants: the
// debounced level changes at most once per update(); an excursion shorter than `debounce` never shows.

#include <cstdint>

#include "firmware/core/ring_buffer.hpp"
#include "firmware/core/time.hpp"

namespace robogame::hal::gpio {

struct DebounceParams {
  core::Duration debounce = std::chrono::milliseconds(20);  // stable this long before a level counts
  // Flapping: within flap_window, at least flap_bursts bursts (edges after a quiet debounce time: one per
  // hand-over, however much it bounces) or flap_edges raw edges (chatter that never settles). Cleared after a
  // quiet flap_window. A hand-over a second is normal play; six are a loose contact.
  core::Duration flap_window = std::chrono::seconds(1);
  unsigned flap_bursts = 6;
  unsigned flap_edges = 48;
  // Stuck: active (ball in cup) without a break for longer than this; zero disables the check. A switch stuck
  // released cannot be told from a player who keeps the ball; the game's own timeout covers that case.
  core::Duration stuck_active_after = std::chrono::seconds(300);
};

class Debouncer {
 public:
  static constexpr std::size_t kMaxFlapEdges = 64;  // flap_edges / flap_bursts above this count as this

  explicit Debouncer(const DebounceParams& params) : params_(params) {}

  // The level read at start: counts at once (nothing to debounce yet).
  void start(core::TimePoint now, bool level);
  // One raw edge at time `at` (the event's own time stamp).
  void edge(core::TimePoint at);
  // Advances to `now` with the line's current level. Returns true when the debounced level changed.
  bool update(core::TimePoint now, bool line_level);

  bool level() const { return level_; }
  // When the debounced level last changed (or start()).
  core::TimePoint changed_at() const { return changed_at_; }
  bool flapping() const { return flapping_; }
  bool stuck(core::TimePoint now) const;
  // Edges and bursts in the current flap window (for reports).
  std::size_t recent_edges() const { return recent_edges_.size(); }
  std::size_t recent_bursts() const { return recent_bursts_.size(); }
  std::uint64_t edges() const { return edges_; }
  std::uint64_t glitches() const { return glitches_; }  // settled back to the same level: a filtered bounce
  std::uint64_t missed_edges() const { return missed_edges_; }  // level changes found without an edge

 private:
  DebounceParams params_;
  bool level_ = false;
  core::TimePoint changed_at_{};
  bool pending_ = false;  // an edge since the last settled level
  core::TimePoint last_edge_{};
  bool flapping_ = false;
  core::RingBuffer<core::TimePoint, kMaxFlapEdges> recent_edges_;
  core::RingBuffer<core::TimePoint, kMaxFlapEdges> recent_bursts_;
  bool any_edge_ = false;
  std::uint64_t edges_ = 0;
  std::uint64_t glitches_ = 0;
  std::uint64_t missed_edges_ = 0;
};

}  // namespace robogame::hal::gpio
