#pragma once
// Compact encoding of a game's path (person and robot) for one BLOB per game.
//
// Layout, little-endian: header {u8 'P', u8 version = 1, u16 0, u32 count, i32 t0_ms}, then per sample
// 12 bytes {u16 dt_ms since the previous sample (saturating at 65535), i16 person_x_cm, i16 person_y_cm,
// i16 robot_x_cm, i16 robot_y_cm, i16 robot_heading_1e-4rad}. A person coordinate of INT16_MIN means no
// person tracked. Positions are clamped to +-327.67 m. 600 samples (5 min at 2 Hz) take 7.2 kB.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "hal/store/records.hpp"

namespace robogame::store {

constexpr std::size_t kPathHeaderBytes = 12;
constexpr std::size_t kPathSampleBytes = 12;

// Appends the encoding of `samples` to `out` (cleared first). Returns nothing; never fails.
void encode_path(std::span<const PathSample> samples, std::vector<std::byte>& out);

// Decodes a blob made by encode_path into `out` (cleared first). Returns false, leaving `out` empty, when the
// blob is not a well-formed path (bad magic/version, length not matching the count).
bool decode_path(std::span<const std::byte> blob, std::vector<PathSample>& out);

// Whether a blob has encode_path's framing (magic, version, length matching the count) and holds
// `expected_samples` samples, without decoding it. Returns false otherwise.
bool path_blob_well_formed(std::span<const std::byte> blob, std::int64_t expected_samples);

// Distance in metres the person walked: the sum of steps between consecutive samples that both have a
// person. Returns 0 for fewer than two such samples.
double person_distance_m(std::span<const PathSample> samples);

}  // namespace robogame::store
