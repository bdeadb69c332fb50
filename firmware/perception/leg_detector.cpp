#include "firmware/perception/leg_detector.hpp"

#include <algorithm>
#include <cmath>

#include "firmware/perception/leg_model.hpp"

namespace robogame::perception {

namespace {

// True when the two points are neighbours on the scan (at most max_gap beams without return between).
bool adjacent_beams(const ScanPoint& a, const ScanPoint& b, int max_gap) {
  return static_cast<int>(b.beam) - static_cast<int>(a.beam) <= max_gap + 1;
}

// True when b follows a without a jump: close enough and at most max_gap_beams beams without return
// between.
bool joins(const ScanPoint& a, const ScanPoint& b, const SegmentationParams& params) {
  const double threshold = jump_threshold(params, std::min(a.range, b.range));
  return adjacent_beams(a, b, params.max_gap_beams) &&
         (a.position - b.position).squared_norm() <= threshold * threshold;
}

// Whether the returns joined to each other around a lone return at index `lone` (without it) stay within
// `max_run` metres end to end: points[..kept) are the returns kept so far (ending with the lone return's
// neighbour before it), points(lone..] the ones still to come. Returns true when they do.
bool short_run_around(std::span<const ScanPoint> points, std::size_t kept, std::size_t lone,
                      const SegmentationParams& params) {
  const double max_run = params.lone_return_max_run;
  std::size_t first = kept - 1;
  while (first > 0 && joins(points[first - 1], points[first], params)) {
    --first;
    if (core::distance(points[first].position, points[kept - 1].position) > max_run) {
      return false;
    }
  }
  std::size_t last = lone + 1;
  while (last + 1 < points.size() && joins(points[last], points[last + 1], params)) {
    ++last;
    if (core::distance(points[last].position, points[lone + 1].position) > max_run) {
      return false;
    }
  }
  return core::distance(points[first].position, points[last].position) <= max_run;
}

// Removes every lone return inside a short run: one nearer than both neighbours that joins neither while
// they would join each other with it taken as a beam without return, and the run so joined spans at most
// lone_return_max_run (a leg or two, not a wall: a thin post in front of a wall is a real lone return).
// A lone return beyond its neighbours is the background seen between two legs: kept.
// Decided on the returns as extracted (two lone returns side by side join each other, so neither goes).
// Never fails.
void drop_lone_returns(const SegmentationParams& params, core::IFixedVector<ScanPoint>& points) {
  const std::size_t n = points.size();
  if (n < 3) {
    return;
  }
  // Most returns join the one before them: that test first, and nothing is moved before the first drop.
  std::size_t kept = 1;
  ScanPoint before = points[0];  // the original neighbour before points[i]
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const ScanPoint p = points[i];
    const ScanPoint& after = points[i + 1];
    const bool lone = !joins(before, p, params) && p.range < std::min(before.range, after.range) &&
                      !joins(p, after, params) && joins(before, after, params) &&
                      short_run_around(points.span(), kept, i, params);
    before = p;
    if (!lone) {
      if (kept != i) {
        points[kept] = p;
      }
      ++kept;
    }
  }
  if (kept == n - 1) {
    return;  // nothing dropped
  }
  points[kept++] = points[n - 1];
  while (points.size() > kept) {
    points.pop_back();
  }
}

}  // namespace

std::size_t extract_points(const core::LaserScan& scan, const BeamTrigTable& trig,
                           const SegmentationParams& params, core::IFixedVector<ScanPoint>& points) {
  points.clear();
  const double max_range = std::min(static_cast<double>(scan.range_max), params.max_range);
  for (std::size_t i = 0; i < scan.count; ++i) {
    const float r = scan.ranges[i];
    if (!scan.echo(i) || static_cast<double>(r) > max_range) {
      continue;
    }
    const double rd = r;
    ScanPoint p;
    p.position = {rd * trig.cos_of(i), rd * trig.sin_of(i)};
    p.range = r;
    p.beam = static_cast<std::uint16_t>(i);
    if (!points.push_back(p)) {
      break;  // cannot happen: points has kMaxBeams capacity and count <= kMaxBeams
    }
  }
  if (params.lone_return_max_run > 0.0) {
    drop_lone_returns(params, points);
  }
  return points.size();
}

double jump_threshold(const SegmentationParams& params, double range) {
  return params.jump_base + params.jump_per_metre * range;
}

std::size_t segment_points(std::span<const ScanPoint> points, const SegmentationParams& params,
                           core::IFixedVector<Segment>& segments, std::size_t beam_count) {
  segments.clear();
  if (points.empty()) {
    return 0;
  }
  std::size_t dropped = 0;
  std::size_t start = 0;
  auto close_segment = [&](std::size_t last) {
    Segment s;
    s.first = static_cast<std::uint16_t>(start);
    s.last = static_cast<std::uint16_t>(last);
    if (start > 0 && adjacent_beams(points[start - 1], points[start], params.max_gap_beams)) {
      s.occluded_before = points[start - 1].range < points[start].range;
    }
    if (last + 1 < points.size() && adjacent_beams(points[last], points[last + 1], params.max_gap_beams)) {
      s.occluded_after = points[last + 1].range < points[last].range;
    }
    if (beam_count > 0) {
      const auto edge = static_cast<std::size_t>(params.max_gap_beams);
      s.occluded_before = s.occluded_before || points[start].beam <= edge;
      s.occluded_after = s.occluded_after || points[last].beam + edge + 1 >= beam_count;
    }
    if (!segments.push_back(s)) {
      ++dropped;
    }
  };
  for (std::size_t i = 1; i < points.size(); ++i) {
    if (!joins(points[i - 1], points[i], params)) {
      close_segment(i - 1);
      start = i;
    }
  }
  close_segment(points.size() - 1);
  return dropped;
}

InscribedAngleStats inscribed_angle_stats(std::span<const ScanPoint> points, std::size_t first,
                                          std::size_t last, int drop_ends_above) {
  InscribedAngleStats stats;
  if (last < first + 2 || last >= points.size()) {
    return stats;
  }
  if (static_cast<int>(last - first + 1) > drop_ends_above) {
    ++first;
    --last;
  }
  const core::Vec2 left = points[first].position;
  const core::Vec2 right = points[last].position;
  double sum = 0.0;
  double sum_sq = 0.0;
  const std::size_t n = last - first - 1;
  for (std::size_t i = first + 1; i < last; ++i) {
    const core::Vec2 to_left = left - points[i].position;
    const core::Vec2 to_right = right - points[i].position;
    const double angle = std::atan2(std::abs(to_left.cross(to_right)), to_left.dot(to_right));
    sum += angle;
    sum_sq += angle * angle;
  }
  const double nd = static_cast<double>(n);
  stats.mean = sum / nd;
  stats.stddev = n > 1 ? std::sqrt(std::max(0.0, (sum_sq - nd * stats.mean * stats.mean) / (nd - 1.0))) : 0.0;
  stats.valid = true;
  return stats;
}

namespace {

// Centre of a leg from the returns [first, last]: their centroid pushed back along the beam by the leg
// radius (the returns lie on the leg's front).
core::Vec2 leg_centre(std::span<const ScanPoint> points, std::size_t first, std::size_t last, double radius) {
  core::Vec2 sum;
  for (std::size_t i = first; i <= last; ++i) {
    sum += points[i].position;
  }
  const core::Vec2 centroid = sum / static_cast<double>(last - first + 1);
  const double r = centroid.norm();
  if (r < 1e-6) {
    return centroid;
  }
  return centroid * ((r + radius) / r);
}

bool is_line(const InscribedAngleStats& s, const LegParams& p) {
  return s.valid && std::abs(s.mean - core::kPi) < p.line_mean_tol && s.stddev < p.line_std_max;
}

bool is_arc(const InscribedAngleStats& s, const LegParams& p) {
  return s.valid && s.mean > p.iav_mean_min && s.mean < p.iav_mean_max && s.stddev < p.iav_std_max;
}

}  // namespace

std::size_t detect_legs(std::span<const ScanPoint> points, std::span<const Segment> segments,
                        const LegParams& params, int max_gap_beams, const LegModel* model,
                        core::IFixedVector<LegCandidate>& legs, LegCandidateVisitor visit,
                        void* visit_context) {
  legs.clear();
  std::size_t dropped = 0;
  const bool learnt = model != nullptr && !model->empty();
  const double min_log_odds = std::log(params.min_probability / (1.0 - params.min_probability));
  const double rule_log_odds = std::log(params.rule_probability / (1.0 - params.rule_probability));
  // Scores one candidate [first, last] and keeps it when it passes. `shape_ok` is the hand-written verdict,
  // used only without a model.
  auto consider = [&](LegCandidate leg, bool shape_ok) {
    const LegFeatures features = compute_leg_features(points, leg.first, leg.last, max_gap_beams);
    leg.log_odds = learnt ? leg_log_odds(*model, features) : rule_log_odds;
    if (visit != nullptr) {
      visit(visit_context, leg, features);
    }
    const bool keep = learnt ? leg.log_odds >= min_log_odds : shape_ok;
    if (keep && !legs.push_back(leg)) {
      ++dropped;
    }
  };
  for (const Segment& s : segments) {
    const std::size_t n = s.size();
    if (static_cast<int>(n) < params.min_points) {
      continue;
    }
    if (s.occluded_before && s.occluded_after) {
      continue;  // hidden on both sides: its true width is unknown
    }
    const bool occluded = s.occluded_before || s.occluded_after;
    const double width = core::distance(points[s.first].position, points[s.last].position);
    const bool shape_tested = static_cast<int>(n) >= params.iav_min_points;
    InscribedAngleStats iav;
    if (shape_tested) {
      iav = inscribed_angle_stats(points, s.first, s.last, params.iav_drop_ends_above);
    }
    const double max_width = occluded ? params.max_occluded_width : params.max_width;
    if (width <= max_width && (width >= params.min_width || occluded)) {
      LegCandidate leg;
      leg.position = leg_centre(points, s.first, s.last, params.leg_radius);
      leg.width = width;
      leg.first = s.first;
      leg.last = s.last;
      leg.occluded = occluded;
      leg.arc_mean = iav.mean;
      leg.arc_std = iav.stddev;
      consider(leg, !is_line(iav, params) && (!shape_tested || is_arc(iav, params)));
      continue;
    }
    if (width > params.merged_min_width && width < params.merged_max_width && !occluded &&
        static_cast<int>(n) >= 2 * params.min_points && !is_line(iav, params)) {
      // Two legs side by side: split the returns at the middle of the chord.
      const core::Vec2 a = points[s.first].position;
      const core::Vec2 chord = points[s.last].position - a;
      const double half = 0.5 * chord.squared_norm();
      std::size_t split = s.first;
      while (split < s.last && (points[split + 1].position - a).dot(chord) < half) {
        ++split;
      }
      if (static_cast<int>(split - s.first + 1) < params.min_points ||
          static_cast<int>(s.last - split) < params.min_points) {
        continue;
      }
      for (int side = 0; side < 2; ++side) {
        LegCandidate leg;
        leg.first = side == 0 ? s.first : static_cast<std::uint16_t>(split + 1);
        leg.last = side == 0 ? static_cast<std::uint16_t>(split) : s.last;
        leg.position = leg_centre(points, leg.first, leg.last, params.leg_radius);
        leg.width = core::distance(points[leg.first].position, points[leg.last].position);
        leg.from_split = true;
        consider(leg, true);
      }
    }
  }
  return dropped;
}

}  // namespace robogame::perception
