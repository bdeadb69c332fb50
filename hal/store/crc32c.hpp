#pragma once
// CRC-32C (Castagnoli), used as a per-row checksum: SQLite checks its b-tree structure but not the bytes of
// a row, so a flipped bit in a stored value would otherwise go unnoticed.

#include <cstddef>
#include <cstdint>
#include <span>

namespace robogame::store {

// Extends `crc` (start with 0) by `bytes`. Returns the new checksum; never fails.
std::uint32_t crc32c(std::span<const std::byte> bytes, std::uint32_t crc = 0);

// Accumulates fields in a fixed little-endian encoding, so the checksum of a row does not depend on the host.
class RowChecksum {
 public:
  RowChecksum& add_u64(std::uint64_t v);
  RowChecksum& add_i64(std::int64_t v) { return add_u64(static_cast<std::uint64_t>(v)); }
  RowChecksum& add_f32(float v);
  RowChecksum& add_bytes(std::span<const std::byte> bytes);
  // Returns the checksum of everything added so far.
  std::uint32_t value() const { return crc_; }

 private:
  std::uint32_t crc_ = 0;
};

}  // namespace robogame::store
