// Compiled as a firmware target would be (firmware/CMakeLists.txt): this include must not be found, so the
// build of this file fails. test/unit/purity/CMakeLists.txt checks that it fails for that reason.
#include "firmware/core/time.hpp"
#include "hal/clock/monotonic_clock.hpp"

robogame::core::TimePoint probe_now() {
  return robogame::hal::monotonic_now();
}
