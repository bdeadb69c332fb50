#include "hal/can/error_frame.hpp"

#include <linux/can/error.h>

namespace robogame::hal::can {

const char* bus_state_name(BusState state) {
  switch (state) {
    case BusState::kErrorActive:
      return "error-active";
    case BusState::kErrorPassive:
      return "error-passive";
    case BusState::kBusOff:
      return "bus-off";
  }
  return "unknown";
}

BusState next_bus_state(BusState current, const struct can_frame& frame) {
  if ((frame.can_id & CAN_ERR_FLAG) == 0) {
    return current;
  }
  const std::uint32_t cls = frame.can_id & CAN_ERR_MASK;
  if ((cls & CAN_ERR_BUSOFF) != 0) {
    return BusState::kBusOff;
  }
  if ((cls & CAN_ERR_RESTARTED) != 0) {
    return BusState::kErrorActive;
  }
  if ((cls & CAN_ERR_CRTL) != 0 && frame.len >= 2) {
    const std::uint8_t ctrl = frame.data[1];
    if ((ctrl & CAN_ERR_CRTL_ACTIVE) != 0) {
      return current == BusState::kBusOff ? current : BusState::kErrorActive;
    }
    if ((ctrl & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0 &&
        current == BusState::kErrorActive) {
      return BusState::kErrorPassive;
    }
  }
  return current;
}

std::uint32_t error_classes_of_interest() {
  return CAN_ERR_BUSOFF | CAN_ERR_CRTL | CAN_ERR_RESTARTED;
}

}  // namespace robogame::hal::can
