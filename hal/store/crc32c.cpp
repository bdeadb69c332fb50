#include "hal/store/crc32c.hpp"

#include <bit>

namespace robogame::store {
namespace {

constexpr std::uint32_t kPolynomialReflected = 0x82F63B78U;

// Slicing-by-8 tables: t[0] is the classic byte table; t[k][b] is the CRC of byte b followed by k zero
// bytes, so eight table lookups advance the CRC by eight bytes at once. Plain arrays (not std::array): the
// start-up check runs this over every stored row, and in unoptimised builds each std::array access would be
// a function call.
struct Tables {
  std::uint32_t t[8][256] = {};
};

constexpr Tables make_tables() {
  Tables tables;
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int bit = 0; bit < 8; ++bit) {
      c = (c & 1U) != 0 ? (c >> 1) ^ kPolynomialReflected : c >> 1;
    }
    tables.t[0][i] = c;
  }
  for (int k = 1; k < 8; ++k) {
    for (std::uint32_t i = 0; i < 256; ++i) {
      const std::uint32_t previous = tables.t[k - 1][i];
      tables.t[k][i] = tables.t[0][previous & 0xFFU] ^ (previous >> 8);
    }
  }
  return tables;
}

constexpr Tables kTables = make_tables();

std::uint32_t load_le32(const unsigned char* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

// Extends the inverted CRC `c` by n bytes at p.
std::uint32_t extend(std::uint32_t c, const unsigned char* p, std::size_t n) {
  const auto& t = kTables.t;
  for (; n >= 8; n -= 8, p += 8) {
    const std::uint32_t lo = c ^ load_le32(p);
    const std::uint32_t hi = load_le32(p + 4);
    c = t[7][lo & 0xFFU] ^ t[6][(lo >> 8) & 0xFFU] ^ t[5][(lo >> 16) & 0xFFU] ^ t[4][lo >> 24] ^
        t[3][hi & 0xFFU] ^ t[2][(hi >> 8) & 0xFFU] ^ t[1][(hi >> 16) & 0xFFU] ^ t[0][hi >> 24];
  }
  for (; n > 0; --n, ++p) {
    c = t[0][(c ^ *p) & 0xFFU] ^ (c >> 8);
  }
  return c;
}

}  // namespace

std::uint32_t crc32c(std::span<const std::byte> bytes, std::uint32_t crc) {
  return ~extend(~crc, reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size());
}

RowChecksum& RowChecksum::add_u64(std::uint64_t v) {
  unsigned char le[8];
  for (int i = 0; i < 8; ++i) {
    le[i] = static_cast<unsigned char>((v >> (8 * i)) & 0xFFU);
  }
  crc_ = ~extend(~crc_, le, sizeof le);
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
