#include "hal/gpio/debounce.hpp"

namespace robogame::hal::gpio {

void Debouncer::start(core::TimePoint now, bool level) {
  level_ = level;
  changed_at_ = now;
  pending_ = false;
  flapping_ = false;
  recent_edges_.clear();
  recent_bursts_.clear();
}

void Debouncer::edge(core::TimePoint at) {
  ++edges_;
  if (!any_edge_ || at - last_edge_ >= params_.debounce) {
    recent_bursts_.push_overwrite(at);
  }
  any_edge_ = true;
  pending_ = true;
  if (at > last_edge_) {
    last_edge_ = at;
  }
  recent_edges_.push_overwrite(at);
}

bool Debouncer::update(core::TimePoint now, bool line_level) {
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
  if (!pending_ && line_level != level_) {
    // The line moved without an event (the kernel's event queue overflowed): debounce it like an edge.
    ++missed_edges_;
    pending_ = true;
    last_edge_ = now;
  }
  if (!pending_ || now - last_edge_ < params_.debounce) {
    return false;
  }
  pending_ = false;
  if (line_level == level_) {
    ++glitches_;
    return false;
  }
  level_ = line_level;
  changed_at_ = last_edge_;
  return true;
}

bool Debouncer::stuck(core::TimePoint now) const {
  return params_.stuck_active_after > core::Duration::zero() && level_ && !pending_ &&
         now - changed_at_ > params_.stuck_active_after;
}

}  // namespace robogame::hal::gpio
