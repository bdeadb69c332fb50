#include "hal/head/ht16k33.hpp"

namespace robogame::hal::head {

Ram ram_from_bitmap(const face::Bitmap& bitmap) {
  Ram ram{};
  for (std::size_t y = 0; y < face::kHeight; ++y) {
    ram[2 * y] = static_cast<std::uint8_t>(bitmap[y] & 0xFFU);
    ram[2 * y + 1] = static_cast<std::uint8_t>(bitmap[y] >> 8U);
  }
  return ram;
}

face::Bitmap bitmap_from_ram(const Ram& ram) {
  face::Bitmap bitmap{};
  for (std::size_t y = 0; y < face::kHeight; ++y) {
    bitmap[y] = static_cast<std::uint16_t>(ram[2 * y] | (ram[2 * y + 1] << 8U));
  }
  return bitmap;
}

std::array<std::uint8_t, kRamBytes + 1> ram_write(const face::Bitmap& bitmap) {
  std::array<std::uint8_t, kRamBytes + 1> out{};
  out[0] = kRamAddress;
  const Ram ram = ram_from_bitmap(bitmap);
  for (std::size_t i = 0; i < kRamBytes; ++i) {
    out[i + 1] = ram[i];
  }
  return out;
}

}  // namespace robogame::hal::head
