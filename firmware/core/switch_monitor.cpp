#include "firmware/core/switch_monitor.hpp"

namespace robogame::core {

void SwitchMonitor::start(core::TimePoint now, bool level) {
  level_ = level;
  changed_at_ = now;
  edge_since_update_ = false;
  flapping_ = false;
  recent_edges_.clear();
  recent_bursts_.clear();
}

void SwitchMonitor::edge(core::TimePoint at) {
  ++edges_;
  if (!any_edge_ || at - last_edge_ >= params_.burst_gap) {
    recent_bursts_.push_overwrite(at);
  }
  any_edge_ = true;
  edge_since_update_ = true;
  if (at > last_edge_) {
    last_edge_ = at;
  }
  recent_edges_.push_overwrite(at);
}

bool SwitchMonitor::update(core::TimePoint now, bool line_level) {
  // Forget edges older than the flap window, then judge flapping.
  for (auto* ring : {&recent_edges_, &recent_bursts_}) {
    while (!ring->empty() && now - ring->oldest() > params_.flap_window) {
      (void)ring->pop();
    }
  }
  auto capped = [](unsigned n) { return n < kMaxFlapEdges ? std::size_t{n} : kMaxFlapEdges; };
  if (recent_edges_.size() >= capped(params_.flap_edges) ||
      recent_bursts_.size() >= capped(params_.flap_bursts)) {
    flapping_ = true;
  } else if (recent_edges_.empty()) {
    flapping_ = false;
  }
  const bool had_edge = edge_since_update_;
  edge_since_update_ = false;
  if (line_level == level_) {
    return false;
  }
  if (!had_edge) {
    ++missed_edges_;  // the line moved without an event (the kernel's event queue overflowed)
  }
  level_ = line_level;
  changed_at_ = had_edge ? last_edge_ : now;
  return true;
}

bool SwitchMonitor::stuck(core::TimePoint now) const {
  return params_.stuck_active_after > core::Duration::zero() && level_ &&
         now - changed_at_ > params_.stuck_active_after;
}

}  // namespace robogame::core
