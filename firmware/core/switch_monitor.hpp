#pragma once
// A switch's line as its adapter saw it (hal/gpio's cup switch), and the switch's health. Pure: edges and
// time come in, nothing is read here, so it lives in the core.
//
// The level is the line's level as last read, with no settle time: whether a new level counts is decided
// by the core alone (the game's [game] cup_settle_s), one threshold for one fact. What stays here is what
// only the edges show: flapping (too many bursts or raw edges in a window) and a switch stuck active.

#include <cstdint>

#include "firmware/core/ring_buffer.hpp"
#include "firmware/core/time.hpp"

namespace robogame::core {

struct SwitchMonitorParams {
  // Edges closer than this belong to one burst (one hand-over, however much it bounces): for the flap
  // check only, the level is never held back by it.
  core::Duration burst_gap = std::chrono::milliseconds(20);
  // Flapping: within flap_window, at least flap_bursts bursts or flap_edges raw edges (chatter that never
  // settles). Cleared after a quiet flap_window. A hand-over a second is normal play; six are a loose
  // contact.
  core::Duration flap_window = std::chrono::seconds(1);
  unsigned flap_bursts = 6;
  unsigned flap_edges = 48;
  // Stuck: active (ball in cup) without a break for longer than this; zero disables the check. A switch stuck
  // released cannot be told from a player who keeps the ball; the game's own timeout covers that case.
  core::Duration stuck_active_after = std::chrono::seconds(300);
};

class SwitchMonitor {
 public:
  static constexpr std::size_t kMaxFlapEdges = 64;  // flap_edges / flap_bursts above this count as this

  explicit SwitchMonitor(const SwitchMonitorParams& params) : params_(params) {}

  // The level read at start.
  void start(core::TimePoint now, bool level);
  // One raw edge at time `at` (the event's own time stamp).
  void edge(core::TimePoint at);
  // Advances to `now` with the line's current level. Returns true when the level changed.
  bool update(core::TimePoint now, bool line_level);

  bool level() const { return level_; }
  // When the level last changed: the latest edge before the read that showed it (or the read, without an
  // edge; or start()).
  core::TimePoint changed_at() const { return changed_at_; }
  bool flapping() const { return flapping_; }
  bool stuck(core::TimePoint now) const;
  // Edges and bursts in the current flap window (for reports).
  std::size_t recent_edges() const { return recent_edges_.size(); }
  std::size_t recent_bursts() const { return recent_bursts_.size(); }
  std::uint64_t edges() const { return edges_; }
  std::uint64_t missed_edges() const { return missed_edges_; }  // level changes found without an edge

 private:
  SwitchMonitorParams params_;
  bool level_ = false;
  core::TimePoint changed_at_{};
  bool edge_since_update_ = false;
  core::TimePoint last_edge_{};
  bool flapping_ = false;
  core::RingBuffer<core::TimePoint, kMaxFlapEdges> recent_edges_;
  core::RingBuffer<core::TimePoint, kMaxFlapEdges> recent_bursts_;
  bool any_edge_ = false;
  std::uint64_t edges_ = 0;
  std::uint64_t missed_edges_ = 0;
};

}  // namespace robogame::core
