#pragma once
// Small deterministic pseudo-random generator (SplitMix64) whose whole state is one integer, so that a
// module can hold it in its own state and a run can be replayed from its seed. Not for cryptography.

#include <cstdint>

namespace robogame::core {

class SplitMix64 {
 public:
  explicit constexpr SplitMix64(std::uint64_t seed = 0x2545F4914F6CDD1DULL) : state_(seed) {}

  // Returns the next 64 random bits; never fails.
  constexpr std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  // Returns a double uniform in [0, 1).
  constexpr double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  // Returns a double uniform in [lo, hi).
  constexpr double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

  constexpr std::uint64_t state() const { return state_; }

 private:
  std::uint64_t state_;
};

}  // namespace robogame::core
