#include "hal/store/path_codec.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace robogame::store {
namespace {

constexpr std::byte kMagic{'P'};
constexpr std::byte kVersion{1};
constexpr std::int16_t kNoPerson = std::numeric_limits<std::int16_t>::min();

void put_u16(std::vector<std::byte>& out, std::uint16_t v) {
  out.push_back(static_cast<std::byte>(v & 0xFFU));
  out.push_back(static_cast<std::byte>(v >> 8));
}
void put_u32(std::vector<std::byte>& out, std::uint32_t v) {
  put_u16(out, static_cast<std::uint16_t>(v & 0xFFFFU));
  put_u16(out, static_cast<std::uint16_t>(v >> 16));
}
std::uint16_t get_u16(const std::byte* p) {
  return static_cast<std::uint16_t>(static_cast<unsigned>(p[0]) | (static_cast<unsigned>(p[1]) << 8));
}
std::uint32_t get_u32(const std::byte* p) {
  return static_cast<std::uint32_t>(get_u16(p)) | (static_cast<std::uint32_t>(get_u16(p + 2)) << 16);
}

// Rounds to a fixed-point step, clamped so that the no-person sentinel is never produced by a real value.
std::int16_t to_fixed(float value, float scale) {
  const float scaled = std::round(value * scale);
  if (!std::isfinite(scaled)) {
    return 0;
  }
  return static_cast<std::int16_t>(std::clamp(scaled, -32767.0F, 32767.0F));
}

}  // namespace

void encode_path(std::span<const PathSample> samples, std::vector<std::byte>& out) {
  out.clear();
  out.reserve(kPathHeaderBytes + samples.size() * kPathSampleBytes);
  out.push_back(kMagic);
  out.push_back(kVersion);
  put_u16(out, 0);
  put_u32(out, static_cast<std::uint32_t>(samples.size()));
  const std::int32_t t0 = samples.empty() ? 0 : samples.front().t_ms;
  put_u32(out, static_cast<std::uint32_t>(t0));
  std::int64_t previous_t = t0;
  for (const PathSample& s : samples) {
    const std::int64_t dt = std::clamp<std::int64_t>(s.t_ms - previous_t, 0, 65535);
    previous_t += dt;
    put_u16(out, static_cast<std::uint16_t>(dt));
    const bool has_person = std::isfinite(s.person_x) && std::isfinite(s.person_y);
    put_u16(out, static_cast<std::uint16_t>(has_person ? to_fixed(s.person_x, 100.0F) : kNoPerson));
    put_u16(out, static_cast<std::uint16_t>(has_person ? to_fixed(s.person_y, 100.0F) : kNoPerson));
    put_u16(out, static_cast<std::uint16_t>(to_fixed(s.robot_x, 100.0F)));
    put_u16(out, static_cast<std::uint16_t>(to_fixed(s.robot_y, 100.0F)));
    put_u16(out, static_cast<std::uint16_t>(to_fixed(s.robot_heading, 10000.0F)));
  }
}

bool decode_path(std::span<const std::byte> blob, std::vector<PathSample>& out) {
  out.clear();
  if (blob.size() < kPathHeaderBytes || blob[0] != kMagic || blob[1] != kVersion) {
    return false;
  }
  const std::uint32_t count = get_u32(blob.data() + 4);
  if (blob.size() != kPathHeaderBytes + static_cast<std::size_t>(count) * kPathSampleBytes) {
    return false;
  }
  out.reserve(count);
  std::int64_t t = static_cast<std::int32_t>(get_u32(blob.data() + 8));
  const auto as_i16 = [](std::uint16_t v) { return static_cast<std::int16_t>(v); };
  for (std::uint32_t i = 0; i < count; ++i) {
    const std::byte* p = blob.data() + kPathHeaderBytes + static_cast<std::size_t>(i) * kPathSampleBytes;
    t += get_u16(p);
    PathSample s;
    s.t_ms = static_cast<std::int32_t>(t);
    const std::int16_t px = as_i16(get_u16(p + 2));
    const std::int16_t py = as_i16(get_u16(p + 4));
    if (px != kNoPerson && py != kNoPerson) {
      s.person_x = static_cast<float>(px) / 100.0F;
      s.person_y = static_cast<float>(py) / 100.0F;
    }
    s.robot_x = static_cast<float>(as_i16(get_u16(p + 6))) / 100.0F;
    s.robot_y = static_cast<float>(as_i16(get_u16(p + 8))) / 100.0F;
    s.robot_heading = static_cast<float>(as_i16(get_u16(p + 10))) / 10000.0F;
    out.push_back(s);
  }
  return true;
}

bool path_blob_well_formed(std::span<const std::byte> blob, std::int64_t expected_samples) {
  if (blob.size() < kPathHeaderBytes || blob[0] != kMagic || blob[1] != kVersion) {
    return false;
  }
  const std::uint32_t count = get_u32(blob.data() + 4);
  return static_cast<std::int64_t>(count) == expected_samples &&
         blob.size() == kPathHeaderBytes + static_cast<std::size_t>(count) * kPathSampleBytes;
}

double person_distance_m(std::span<const PathSample> samples) {
  double total = 0.0;
  for (std::size_t i = 1; i < samples.size(); ++i) {
    const PathSample& a = samples[i - 1];
    const PathSample& b = samples[i];
    if (std::isfinite(a.person_x) && std::isfinite(b.person_x)) {
      total += std::hypot(static_cast<double>(b.person_x - a.person_x),
                          static_cast<double>(b.person_y - a.person_y));
    }
  }
  return total;
}

}  // namespace robogame::store
