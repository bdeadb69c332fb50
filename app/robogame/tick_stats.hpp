#pragma once
// Per-tick timing of the control loop: how long each tick's work took and how late it started, as a fixed
// log2 histogram (no allocation), plus overrun counts. Read by the health report.

#include <array>
#include <cstdint>

#include "firmware/core/time.hpp"

namespace robogame::app {

class TickStats {
 public:
  // Buckets: [0,1) us, [1,2), [2,4), ... doubling; the last bucket holds everything above.
  static constexpr std::size_t kBuckets = 24;

  // Records one tick: its work duration, how late it started after its deadline, and how many deadlines
  // were missed before it (0 normally).
  void record(core::Duration work, core::Duration lateness, std::uint64_t missed_deadlines);

  std::uint64_t ticks() const { return ticks_; }
  std::uint64_t overruns() const { return overruns_; }
  std::uint64_t missed_deadlines() const { return missed_; }
  core::Duration max_work() const { return max_work_; }
  core::Duration max_lateness() const { return max_lateness_; }
  // Upper bound of the bucket holding the q-quantile (0..1) of work durations; zero when empty.
  core::Duration work_quantile(double q) const;
  const std::array<std::uint64_t, kBuckets>& histogram() const { return histogram_; }

  void reset() { *this = TickStats{}; }

 private:
  std::array<std::uint64_t, kBuckets> histogram_{};
  std::uint64_t ticks_ = 0;
  std::uint64_t overruns_ = 0;
  std::uint64_t missed_ = 0;
  core::Duration max_work_{};
  core::Duration max_lateness_{};

 public:
  // A tick counts as an overrun when its work took longer than the period or a deadline was missed.
  core::Duration period{};
};

}  // namespace robogame::app
