#pragma once
// A classic CAN data frame as the core sees it: an 11-bit identifier, a length and eight data bytes. The hal
// converts it to and from the kernel's struct can_frame; error, remote and extended frames never reach here.

#include <array>
#include <cstdint>

namespace robogame::protocol {

struct CanFrame {
  std::uint32_t id = 0;  // 11-bit COB-ID (0x000..0x7FF)
  std::uint8_t dlc = 0;  // 0..8
  std::array<std::uint8_t, 8> data{};

  friend constexpr bool operator==(const CanFrame&, const CanFrame&) = default;
};

inline constexpr std::uint32_t kMaxStandardId = 0x7FF;

}  // namespace robogame::protocol
