#pragma once
// The latest positions of a track, one per scan in which it had legs, so that confirmation can ask how far
// it went over its latest N scans and along how long a path: a track born on someone who stood or turned
// first is confirmed once they walk, where a count since birth would keep the stand or the turn forever.
// Fixed capacity; the oldest position is forgotten first. Nothing allocates.

#include <algorithm>
#include <array>
#include <cstddef>

#include "firmware/core/vec2.hpp"

namespace robogame::perception {

template <std::size_t Capacity>
class RecentPath {
  static_assert(Capacity >= 2, "a path needs two positions");

 public:
  // Forgets everything; `start` is the first position.
  void reset(core::Vec2 start) {
    size_ = 0;
    next_ = 0;
    add(start);
  }

  void add(core::Vec2 p) {
    positions_[next_] = p;
    next_ = (next_ + 1) % Capacity;
    size_ = std::min(size_ + 1, Capacity);
  }

  // Straight-line distance from the position `window - 1` entries back (or the oldest kept) to the latest.
  double travel(std::size_t window) const {
    const std::size_t n = used(window);
    return n < 2 ? 0.0 : core::distance(back(n - 1), back(0));
  }

  // Length of the path through the latest `window` positions (or all kept).
  double length(std::size_t window) const {
    const std::size_t n = used(window);
    double sum = 0.0;
    for (std::size_t k = 1; k < n; ++k) {
      sum += core::distance(back(k), back(k - 1));
    }
    return sum;
  }

  std::size_t size() const { return size_; }

 private:
  std::size_t used(std::size_t window) const { return std::min({window, size_, Capacity}); }
  // The position k entries before the latest (k = 0: the latest).
  core::Vec2 back(std::size_t k) const { return positions_[(next_ + Capacity - 1 - k) % Capacity]; }

  std::array<core::Vec2, Capacity> positions_{};
  std::size_t next_ = 0;
  std::size_t size_ = 0;
};

}  // namespace robogame::perception
