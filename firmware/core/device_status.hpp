#pragma once
// What a device adapter reports on every tick, and all it reports about its health: whether it is
// connected and free of faults it detected itself, and when its latest sample was measured. Whether that
// sample is too old is decided by the core alone (ControllerParams: one timeout per device), not here.

#include "firmware/core/time.hpp"

namespace robogame::core {

struct DeviceStatus {
  bool ok = false;    // the adapter is connected and reports no fault
  TimePoint stamp{};  // when the latest sample was measured (host monotonic)
};

}  // namespace robogame::core
