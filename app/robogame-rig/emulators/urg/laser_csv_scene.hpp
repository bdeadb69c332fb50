#pragma once
// A URG scene read from a laser CSV recording, plain or .gz (layout in test/data/laser/README.md): scans
// are played in a loop at their recorded pace; each beam is mapped to the URG-04LX step nearest its angle,
// steps without a beam or with inf/nan/out-of-range values get error code 0 (no return). Loading
// allocates; the callback does not.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "app/robogame-rig/emulators/urg/urg_emulator.hpp"

namespace robogame::rig {

class LaserCsvScene {
 public:
  // Reads `path`. Returns false (with error()) when the file cannot be read or holds no scan.
  bool load(const std::string& path);
  // Fills ranges_mm for the recorded scan at `timestamp_ms` since the start (played in a loop).
  void fill(std::uint32_t timestamp_ms, std::span<std::uint32_t> ranges_mm) const;
  // A scene callback for UrgEmulator that shares this object (which must outlive the emulator).
  UrgScene scene() const {
    return [this](std::uint32_t t, std::span<std::uint32_t> r) { fill(t, r); };
  }
  std::size_t scans() const { return times_ms_.size(); }
  const std::string& error() const { return error_; }

 private:
  std::vector<double> times_ms_;                   // from the first scan
  std::vector<std::vector<std::uint32_t>> steps_;  // per scan, UrgEmulator::kSteps values
  std::string error_;
};

}  // namespace robogame::rig
