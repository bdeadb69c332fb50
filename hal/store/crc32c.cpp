#include "hal/store/crc32c.hpp"

#include <array>
#include <bit>
#include <cstring>

namespace robogame::store {
namespace {

constexpr std::uint32_t kPolynomialReflected = 0x82F63B78U;

constexpr std::array<std::uint32_t, 256> make_table() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int bit = 0; bit < 8; ++bit) {
      c = (c & 1U) != 0 ? (c >> 1) ^ kPolynomialReflected : c >> 1;
    }
    table[i] = c;
  }
  return table;
}

constexpr std::array<std::uint32_t, 256> kTable = make_table();

}  // namespace

std::uint32_t crc32c(std::span<const std::byte> bytes, std::uint32_t crc) {
  std::uint32_t c = ~crc;
  for (std::byte b : bytes) {
    c = kTable[(c ^ static_cast<std::uint32_t>(b)) & 0xFFU] ^ (c >> 8);
  }
  return ~c;
}

RowChecksum& RowChecksum::add_u64(std::uint64_t v) {
  std::array<std::byte, 8> le{};
  for (std::size_t i = 0; i < le.size(); ++i) {
    le[i] = static_cast<std::byte>((v >> (8 * i)) & 0xFFU);
  }
  crc_ = crc32c(le, crc_);
  return *this;
}

RowChecksum& RowChecksum::add_f32(float v) {
  return add_u64(std::bit_cast<std::uint32_t>(v));
}

RowChecksum& RowChecksum::add_bytes(std::span<const std::byte> bytes) {
  add_u64(bytes.size());
  crc_ = crc32c(bytes, crc_);
  return *this;
}

}  // namespace robogame::store
