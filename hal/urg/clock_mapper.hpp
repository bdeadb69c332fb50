#pragma once
// Maps the sensor's millisecond clock to the host's monotonic clock. Every scan gives one pair (sensor time,
// host arrival time); arrival = sensor time + offset + drift * t + latency, with latency >= 0 and varying.
// Taking minima over blocks of samples removes most of the latency; a least-squares line through the
// block minima gives the drift, and the lowest line of that slope under the minima gives the offset. Fixed
// storage, no allocation.

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/core/time.hpp"

namespace robogame::hal::urg {

struct ClockMapperParams {
  std::size_t block_samples = 10;  // samples per block minimum (1 s at 10 Hz)
  double max_drift = 1e-3;         // |drift| is clamped to this (1000 ppm: far beyond any crystal)
};

class ClockMapper {
 public:
  static constexpr std::size_t kBlocks = 32;  // 32 s of history at 10 Hz

  explicit ClockMapper(ClockMapperParams params = {}) : params_(params) {}

  // Adds one sample: the sensor time (unwrapped milliseconds) of a reply and the host time it arrived.
  void add(std::int64_t sensor_ms, core::TimePoint host_arrival);
  // Returns the host time of sensor time `sensor_ms`; before the first sample, time zero.
  core::TimePoint to_host(std::int64_t sensor_ms) const;
  // Forgets everything (the sensor's clock restarts when it is reset or replugged).
  void reset();

  double drift() const { return drift_; }
  std::int64_t offset_ns() const { return offset_ns_; }
  std::size_t samples() const { return samples_; }

 private:
  struct Block {
    double sensor_ms = 0.0;
    std::int64_t min_delta_ns = 0;  // min(host - sensor) over the block
  };
  void refit();

  ClockMapperParams params_;
  std::array<Block, kBlocks> blocks_{};
  std::size_t block_count_ = 0;
  std::size_t block_head_ = 0;
  Block current_{};
  std::size_t current_n_ = 0;
  std::size_t samples_ = 0;
  std::int64_t ref_ms_ = 0;     // sensor time the line is anchored at
  std::int64_t offset_ns_ = 0;  // host - sensor at ref_ms_
  double drift_ = 0.0;          // d(host - sensor)/d(sensor)
};

}  // namespace robogame::hal::urg
