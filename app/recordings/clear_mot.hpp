#pragma once
// CLEAR MOT scoring (Bernardin and Stiefelhagen 2008) of tracker output against hand labels.

#include <cstddef>
#include <vector>

#include "app/recordings/recordings.hpp"

namespace robogame::recordings {

struct ClearMotResult {
  std::size_t frames = 0;  // scans that carry at least one label
  std::size_t labels = 0;
  std::size_t matches = 0;
  std::size_t misses = 0;
  std::size_t false_positives = 0;  // tracks in labelled scans matched to no label
  std::size_t id_switches = 0;
  double motp = 0.0;  // mean distance of the matches (m)
  double mota = 0.0;  // 1 - (misses + false positives + switches) / labels
};

// Scores `tracks` (rows t,track_id,x,y) against `labels` (t,id,x,y) with a match gate of `gate` metres.
// `scan_times` are the times of every scan of the recording, ascending: a label belongs to the latest scan
// whose t is not after the label's t, and a track row to the scan whose t equals its own. Per frame, matches
// kept from the previous frame (same label id and track id, still within the gate) are kept; the rest is
// assigned by minimum total distance. Returns the totals.
ClearMotResult score_clear_mot(const std::vector<double>& scan_times, const std::vector<PositionRow>& tracks,
                               const std::vector<PositionRow>& labels, double gate);

}  // namespace robogame::recordings
