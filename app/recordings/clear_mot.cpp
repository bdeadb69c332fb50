#include "app/recordings/clear_mot.hpp"

#include <algorithm>
#include <map>
#include <memory>

#include "firmware/perception/assignment.hpp"

namespace robogame::recordings {

namespace {

constexpr std::size_t kMaxPerFrame = 64;
constexpr double kForbidden = 1e9;

// Index of the latest scan whose time is not after t (with a nanosecond of slack for rounding), or -1.
long frame_of(const std::vector<double>& scan_times, double t) {
  const auto it = std::upper_bound(scan_times.begin(), scan_times.end(), t + 1e-9);
  return static_cast<long>(it - scan_times.begin()) - 1;
}

}  // namespace

ClearMotResult score_clear_mot(const std::vector<double>& scan_times, const std::vector<PositionRow>& tracks,
                               const std::vector<PositionRow>& labels, double gate, double settle_s,
                               int min_returns) {
  ClearMotResult result;
  std::map<long, std::vector<const PositionRow*>> labels_of;
  std::map<long, std::vector<const PositionRow*>> tracks_of;
  std::map<long, double> first_seen;  // label id -> time of its first label
  for (const PositionRow& l : labels) {
    labels_of[frame_of(scan_times, l.t)].push_back(&l);
    const auto [it, fresh] = first_seen.try_emplace(l.id, l.t);
    it->second = std::min(it->second, l.t);
  }
  for (const PositionRow& t : tracks) {
    tracks_of[frame_of(scan_times, t.t)].push_back(&t);
  }
  auto solver = std::make_unique<perception::AssignmentSolver<kMaxPerFrame, 2 * kMaxPerFrame>>();
  std::map<long, long> last_track_of_label;  // label id -> track id of its latest match
  double distance_sum = 0.0;
  for (const auto& [frame, frame_labels] : labels_of) {
    ++result.frames;
    result.labels += frame_labels.size();
    static const std::vector<const PositionRow*> kNone;
    const auto found = tracks_of.find(frame);
    const auto& frame_tracks = (frame >= 0 && found != tracks_of.end()) ? found->second : kNone;
    std::vector<long> match_of_label(frame_labels.size(), -1);  // index into frame_tracks
    std::vector<bool> track_used(frame_tracks.size(), false);
    // 1. Keep last frame's correspondences that are still within the gate.
    for (std::size_t i = 0; i < frame_labels.size(); ++i) {
      const auto prev = last_track_of_label.find(frame_labels[i]->id);
      if (prev == last_track_of_label.end()) {
        continue;
      }
      for (std::size_t j = 0; j < frame_tracks.size(); ++j) {
        if (!track_used[j] && frame_tracks[j]->id == prev->second &&
            std::hypot(frame_tracks[j]->x - frame_labels[i]->x, frame_tracks[j]->y - frame_labels[i]->y) <
                gate) {
          match_of_label[i] = static_cast<long>(j);
          track_used[j] = true;
          break;
        }
      }
    }
    // 2. Assign the rest by minimum total distance within the gate.
    std::vector<std::size_t> open_labels;
    std::vector<std::size_t> open_tracks;
    for (std::size_t i = 0; i < frame_labels.size(); ++i) {
      if (match_of_label[i] < 0) {
        open_labels.push_back(i);
      }
    }
    for (std::size_t j = 0; j < frame_tracks.size(); ++j) {
      if (!track_used[j]) {
        open_tracks.push_back(j);
      }
    }
    const std::size_t rows = std::min(open_labels.size(), kMaxPerFrame);
    const std::size_t cols = std::min(open_tracks.size(), kMaxPerFrame);
    if (rows > 0 && cols > 0) {
      solver->reset(rows, cols + rows, kForbidden);
      for (std::size_t r = 0; r < rows; ++r) {
        const PositionRow& l = *frame_labels[open_labels[r]];
        for (std::size_t c = 0; c < cols; ++c) {
          const PositionRow& t = *frame_tracks[open_tracks[c]];
          const double d = std::hypot(t.x - l.x, t.y - l.y);
          if (d < gate) {
            solver->set(r, c, d);
          }
        }
        solver->set(r, cols + r, gate);
      }
      solver->solve();
      for (std::size_t r = 0; r < rows; ++r) {
        const std::size_t c = solver->column_of(r);
        if (c < cols && solver->get(r, c) < gate) {
          match_of_label[open_labels[r]] = static_cast<long>(open_tracks[c]);
          track_used[open_tracks[c]] = true;
        }
      }
    }
    // 3. Count.
    for (std::size_t i = 0; i < frame_labels.size(); ++i) {
      const PositionRow& l = *frame_labels[i];
      const bool settled = l.t - first_seen[l.id] >= settle_s - 1e-9;
      const bool seen = settled && (l.returns < 0 || l.returns >= min_returns);
      result.settled_labels += settled ? 1 : 0;
      result.seen_settled_labels += seen ? 1 : 0;
      if (match_of_label[i] < 0) {
        ++result.misses;
        continue;
      }
      const PositionRow& t = *frame_tracks[static_cast<std::size_t>(match_of_label[i])];
      ++result.matches;
      result.settled_matches += settled ? 1 : 0;
      result.seen_settled_matches += seen ? 1 : 0;
      distance_sum += std::hypot(t.x - l.x, t.y - l.y);
      const auto prev = last_track_of_label.find(l.id);
      if (prev != last_track_of_label.end() && prev->second != t.id) {
        ++result.id_switches;
      }
      last_track_of_label[l.id] = t.id;
    }
    result.false_positives +=
        static_cast<std::size_t>(std::count(track_used.begin(), track_used.end(), false));
  }
  result.motp = result.matches > 0 ? distance_sum / static_cast<double>(result.matches) : 0.0;
  result.mota = result.labels > 0
                    ? 1.0 - static_cast<double>(result.misses + result.false_positives + result.id_switches) /
                                static_cast<double>(result.labels)
                    : 0.0;
  return result;
}

}  // namespace robogame::recordings
