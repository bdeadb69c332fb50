#pragma once
// The simulator's random numbers: one seeded generator per source of noise, so that a run is the same for a
// seed on every machine (std::normal_distribution differs between standard libraries, so the normal
// variates are made here from the generator's bits).

#include <cmath>
#include <cstdint>
#include <random>

namespace robogame::sim {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  // Returns a double uniform in [0, 1).
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Returns a double uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Returns true with probability p.
  bool chance(double p) { return uniform() < p; }
  // Returns a normal variate with mean 0 and standard deviation sigma (Box-Muller, one of the pair kept).
  double normal(double sigma) {
    if (have_spare_) {
      have_spare_ = false;
      return spare_ * sigma;
    }
    double u = uniform();
    while (u <= 0.0) {
      u = uniform();
    }
    const double v = uniform();
    const double r = std::sqrt(-2.0 * std::log(u));
    spare_ = r * std::sin(2.0 * 3.14159265358979323846 * v);
    have_spare_ = true;
    return r * std::cos(2.0 * 3.14159265358979323846 * v) * sigma;
  }
  // Returns a seed for a child generator, so that each noise source has its own stream.
  std::uint64_t fork() { return engine_(); }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool have_spare_ = false;
};

}  // namespace robogame::sim
