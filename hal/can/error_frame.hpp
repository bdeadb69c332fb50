#pragma once
// SocketCAN error frames (linux/can/error.h): what the controller reports about the bus. Pure decoding,
// shared by the raw socket and the rig (whose emulated bus sends the same 16-byte records).

#include <cstdint>

#include <linux/can.h>

namespace robogame::hal::can {

enum class BusState : std::uint8_t {
  kErrorActive,   // normal
  kErrorPassive,  // error counters above 127: still on the bus, others may not hear our error flags
  kBusOff,        // counters above 255: the controller takes no part in bus traffic until restarted
};

// Returns a stable lower-case name ("bus-off"). Never fails.
const char* bus_state_name(BusState state);

// The bus state after error frame `frame` in state `current`: bus-off wins, "restarted" and "back to error
// active" return to active, error-passive controller reports move an active bus to passive. Returns `current`
// for error frames that say nothing about the state (lost arbitration, protocol errors) and for data frames.
BusState next_bus_state(BusState current, const struct can_frame& frame);

// Error classes we ask the kernel for (CAN_RAW_ERR_FILTER).
std::uint32_t error_classes_of_interest();

}  // namespace robogame::hal::can
