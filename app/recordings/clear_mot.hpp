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
  // Of the labels at least settle_s after the first label of their id (all of them for settle_s 0): how
  // many, and how many of those matched. Scored as all the others; the share says how a tracker does once
  // it has had settle_s to find a person.
  std::size_t settled_labels = 0;
  std::size_t settled_matches = 0;
  // The same for the settled labels the scan shows: those with at least min_returns returns on the
  // person's legs (PositionRow::returns; a label without the count is taken as shown). A person hidden
  // behind someone or something is no fair target for a tracker of that scan.
  std::size_t seen_settled_labels = 0;
  std::size_t seen_settled_matches = 0;
};

// Scores `tracks` (rows t,track_id,x,y) against `labels` (t,id,x,y) with a match gate of `gate` metres.
// `scan_times` are the times of every scan of the recording, ascending: a label belongs to the latest scan
// whose t is not after the label's t, and a track row to the scan whose t equals its own. Per frame, matches
// kept from the previous frame (same label id and track id, still within the gate) are kept; the rest is
// assigned by minimum total distance. Labels less than settle_s after the first label of their id are left
// out of settled_labels and settled_matches only; labels with fewer than min_returns returns also out of
// seen_settled_labels and seen_settled_matches. Returns the totals.
ClearMotResult score_clear_mot(const std::vector<double>& scan_times, const std::vector<PositionRow>& tracks,
                               const std::vector<PositionRow>& labels, double gate, double settle_s = 0.0,
                               int min_returns = 1);

}  // namespace robogame::recordings
