#pragma once
// Short-term model of static returns: a toroidal grid in the odometry frame counting, per cell, how
// persistently it returns laser hits. Walls, table and chair legs and door frames become "static" after a
// couple of seconds; a walking person's legs never stay long enough in one cell. Fixed size, no allocation:
// a cell whose key differs from the queried one (the grid wrapped) reads as empty and is reset on write.

#include <array>
#include <cmath>
#include <cstdint>

#include "firmware/core/vec2.hpp"
#include "firmware/perception/params.hpp"

namespace robogame::perception {

class StaticReturnMap {
 public:
  static constexpr int kSide = 128;  // cells per side: 12.8 m at 0.1 m covers the URG-04LX's 5.6 m reach

  explicit StaticReturnMap(const StaticMapParams& params = {}) : params_(params) {}

  void set_params(const StaticMapParams& params) { params_ = params; }
  // Forgets everything.
  void clear() {
    cells_.fill(Cell{});
    scan_ = 1;
  }
  // Starts a new scan: every cell not hit in it loses one point of score.
  void begin_scan() { ++scan_; }

  // Score of the cell holding `p` after the decay since its last hit; 0 when unknown.
  int score_at(core::Vec2 p) const {
    const Key k = key_of(p);
    const Cell& c = cells_[index_of(k)];
    if (c.last_scan == 0 || c.kx != k.x || c.ky != k.y) {
      return 0;
    }
    const std::uint32_t missed = scan_ - c.last_scan - (c.last_scan < scan_ ? 1U : 0U);
    return missed >= c.score ? 0 : static_cast<int>(c.score - missed);
  }
  // Returns true when the cell holding `p` has been hit persistently enough to be static.
  bool is_static(core::Vec2 p) const { return score_at(p) >= params_.static_score; }

  // Records a return at `p` in the current scan (a cell counts once per scan).
  void add(core::Vec2 p) {
    const Key k = key_of(p);
    Cell& c = cells_[index_of(k)];
    if (c.last_scan == scan_ && c.kx == k.x && c.ky == k.y) {
      return;
    }
    const int current = score_at(p);
    c.kx = k.x;
    c.ky = k.y;
    c.score = static_cast<std::uint8_t>(current + 1 > params_.max_score ? params_.max_score : current + 1);
    c.last_scan = scan_;
  }

 private:
  struct Key {
    std::int16_t x;
    std::int16_t y;
  };
  struct Cell {
    std::int16_t kx = 0;
    std::int16_t ky = 0;
    std::uint32_t last_scan = 0;  // 0 = never hit
    std::uint8_t score = 0;
  };

  Key key_of(core::Vec2 p) const {
    const double inv = 1.0 / params_.cell_size;
    return {static_cast<std::int16_t>(static_cast<int>(std::floor(p.x * inv))),
            static_cast<std::int16_t>(static_cast<int>(std::floor(p.y * inv)))};
  }
  static std::size_t index_of(Key k) {
    const auto ux = static_cast<std::uint32_t>(static_cast<std::uint16_t>(k.x)) & (kSide - 1);
    const auto uy = static_cast<std::uint32_t>(static_cast<std::uint16_t>(k.y)) & (kSide - 1);
    return static_cast<std::size_t>(ux) * kSide + uy;
  }

  StaticMapParams params_;
  std::uint32_t scan_ = 1;
  std::array<Cell, static_cast<std::size_t>(kSide) * kSide> cells_{};
};

}  // namespace robogame::perception
