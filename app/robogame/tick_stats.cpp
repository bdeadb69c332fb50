#include "app/robogame/tick_stats.hpp"

#include <bit>

namespace robogame::app {

void TickStats::record(core::Duration work, core::Duration lateness, std::uint64_t missed_deadlines) {
  ++ticks_;
  const auto us = static_cast<std::uint64_t>(std::max<std::int64_t>(0, work.count() / 1000));
  // bit_width returns the argument's type (64 bits); a bucket index fits any size_t, also on armhf.
  const auto bits = static_cast<std::size_t>(std::bit_width(us));
  const std::size_t bucket = std::min<std::size_t>(kBuckets - 1, bits);
  ++histogram_[bucket];
  if (work > max_work_) {
    max_work_ = work;
  }
  if (lateness > max_lateness_) {
    max_lateness_ = lateness;
  }
  missed_ += missed_deadlines;
  if (missed_deadlines > 0 || (period > core::Duration::zero() && work > period)) {
    ++overruns_;
  }
}

core::Duration TickStats::work_quantile(double q) const {
  if (ticks_ == 0) {
    return core::Duration::zero();
  }
  const auto target = static_cast<std::uint64_t>(q * static_cast<double>(ticks_));
  std::uint64_t seen = 0;
  for (std::size_t b = 0; b < kBuckets; ++b) {
    seen += histogram_[b];
    if (seen > target || seen == ticks_) {
      return std::chrono::microseconds(std::int64_t{1} << b);
    }
  }
  return max_work_;
}

}  // namespace robogame::app
