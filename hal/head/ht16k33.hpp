#pragma once
// The HT16K33 LED matrix driver as the head uses it (docs/head.md): its command bytes and the layout of
// its 16-byte display RAM. Pure: shared by the adapter (hal/head) and the rig's emulated chip.
//
// The chip drives 16 ROW outputs (anodes) against 8 COM outputs (cathodes). RAM byte 2c holds ROW0..7 of
// COM c (bit r = ROW r), byte 2c + 1 holds ROW8..15. The head wires COM c to the face's row c (top = 0) and
// ROW r to column r (left = 0), so byte 2y is columns 0..7 of row y and byte 2y + 1 columns 8..15.

#include <array>
#include <cstdint>
#include <span>

#include "firmware/face/face.hpp"

namespace robogame::hal::head {

inline constexpr std::uint8_t kCmdOscillatorOn = 0x21;  // system setup, S = 1: leave standby
inline constexpr std::uint8_t kCmdOscillatorOff = 0x20;
inline constexpr std::uint8_t kCmdDisplaySetup =
    0x80;  // | 1 display on, | blink << 1 (0 off, 1 2 Hz, 2 1 Hz, 3 0.5 Hz)
inline constexpr std::uint8_t kCmdDisplayOn = 0x81;  // display on, no blinking
inline constexpr std::uint8_t kCmdDimming = 0xE0;    // | 0..15: duty (n + 1) / 16
inline constexpr std::uint8_t kRamAddress =
    0x00;  // a write starting with 0x00..0x0F fills the RAM from there
inline constexpr std::size_t kRamBytes = 16;
inline constexpr std::uint8_t kMaxBrightness = 15;
inline constexpr std::uint8_t kFirstAddress = 0x70;  // 7-bit I2C address with A2..A0 open
inline constexpr std::uint8_t kLastAddress = 0x77;

using Ram = std::array<std::uint8_t, kRamBytes>;

// The RAM image of a face bitmap. Never fails.
Ram ram_from_bitmap(const face::Bitmap& bitmap);
// The face bitmap an image shows. Never fails.
face::Bitmap bitmap_from_ram(const Ram& ram);

// One write transaction that sets the whole RAM: the address byte 0x00 and the 16 data bytes (the chip's
// address pointer advances by itself). Never fails.
std::array<std::uint8_t, kRamBytes + 1> ram_write(const face::Bitmap& bitmap);

}  // namespace robogame::hal::head
