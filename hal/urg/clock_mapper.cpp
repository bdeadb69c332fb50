#include "hal/urg/clock_mapper.hpp"

#include <algorithm>
#include <cmath>

namespace robogame::hal::urg {

void ClockMapper::reset() {
  block_count_ = 0;
  block_head_ = 0;
  current_n_ = 0;
  samples_ = 0;
  offset_ns_ = 0;
  drift_ = 0.0;
  ref_ms_ = 0;
}

void ClockMapper::add(std::int64_t sensor_ms, core::TimePoint host_arrival) {
  const std::int64_t delta = core::to_ns(host_arrival) - sensor_ms * 1'000'000;
  if (samples_ == 0) {
    ref_ms_ = sensor_ms;
    offset_ns_ = delta;
  }
  ++samples_;
  if (current_n_ == 0 || delta < current_.min_delta_ns) {
    current_.min_delta_ns = delta;
    current_.sensor_ms = static_cast<double>(sensor_ms);
  }
  ++current_n_;
  if (block_count_ < 2) {
    // Not enough history for a slope yet: offset = lowest delta seen, no drift.
    offset_ns_ = std::min(offset_ns_, delta);
  }
  if (current_n_ >= params_.block_samples) {
    blocks_[block_head_] = current_;
    block_head_ = (block_head_ + 1) % kBlocks;
    block_count_ = std::min(block_count_ + 1, kBlocks);
    current_n_ = 0;
    if (block_count_ >= 2) {
      refit();
    }
  }
}

void ClockMapper::refit() {
  double mean_s = 0.0;
  double mean_d = 0.0;
  for (std::size_t i = 0; i < block_count_; ++i) {
    mean_s += blocks_[i].sensor_ms;
    mean_d += static_cast<double>(blocks_[i].min_delta_ns);
  }
  const auto n = static_cast<double>(block_count_);
  mean_s /= n;
  mean_d /= n;
  double sxx = 0.0;
  double sxy = 0.0;
  for (std::size_t i = 0; i < block_count_; ++i) {
    const double ds = blocks_[i].sensor_ms - mean_s;
    sxx += ds * ds;
    sxy += ds * (static_cast<double>(blocks_[i].min_delta_ns) - mean_d);
  }
  // Slope in ns per ms; drift is dimensionless (ns per ns).
  const double slope = sxx > 0.0 ? sxy / sxx : 0.0;
  drift_ = std::clamp(slope / 1e6, -params_.max_drift, params_.max_drift);
  // Lowest line of that slope that stays under every block minimum, anchored at the newest block.
  const std::size_t newest = (block_head_ + kBlocks - 1) % kBlocks;
  const double ref = blocks_[newest].sensor_ms;
  double lowest = 0.0;
  for (std::size_t i = 0; i < block_count_; ++i) {
    const double d =
        static_cast<double>(blocks_[i].min_delta_ns) - drift_ * 1e6 * (blocks_[i].sensor_ms - ref);
    lowest = i == 0 ? d : std::min(lowest, d);
  }
  ref_ms_ = static_cast<std::int64_t>(ref);
  offset_ns_ = static_cast<std::int64_t>(std::llround(lowest));
}

core::TimePoint ClockMapper::to_host(std::int64_t sensor_ms) const {
  if (samples_ == 0) {
    return core::TimePoint{};
  }
  const double since_ref_ms = static_cast<double>(sensor_ms - ref_ms_);
  const auto drift_ns = static_cast<std::int64_t>(std::llround(drift_ * 1e6 * since_ref_ms));
  return core::time_from_ns(sensor_ms * 1'000'000 + offset_ns_ + drift_ns);
}

}  // namespace robogame::hal::urg
