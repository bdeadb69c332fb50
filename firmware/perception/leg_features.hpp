#pragma once
// Geometric features of one laser segment for the learnt leg classifier (leg_model.hpp). In the spirit of
// Arras et al. 2007 (point count, width, linearity, circularity, fitted radius, boundary length and
// regularity, mean curvature) with the inscribed angle of Xavier et al. 2005 and the range jumps to the
// neighbouring returns (a free-standing leg has farther returns on both sides, a piece of a wall does not).
// compute_leg_features (leg_detector.hpp) fills them from the tracker's fixed buffers: nothing allocates.

#include <array>
#include <cstddef>
#include <string_view>

namespace robogame::perception {

// The order is part of the model file format (leg_model_file): add new features at the end only, and
// bump the model format when the meaning of one changes.
enum class LegFeature : std::size_t {
  kPointCount,          // returns in the segment
  kWidth,               // m, first to last return
  kLinearity,           // m, RMS distance of the returns from their best-fit line
  kCircularity,         // m, RMS distance of the returns from their best-fit circle
  kRadius,              // m, of that circle (capped at kMaxFittedRadius; a straight run gives the cap)
  kBoundaryLength,      // m, sum of the distances between consecutive returns
  kBoundaryRegularity,  // m, standard deviation of those distances
  kMeanCurvature,       // 1/m, mean curvature of consecutive return triples (Menger curvature)
  kArcMean,             // rad, inscribed angle mean (0 when fewer than three returns)
  kArcStd,              // rad, inscribed angle standard deviation
  kJumpBefore,          // m, range of the neighbouring return before minus the segment's first range
  kJumpAfter,           // m, the same after the segment (capped at +-kMaxJump; no neighbour = +kMaxJump)
  kRange,               // m, distance of the returns' centroid from the laser
  kSpread,              // m, RMS distance of the returns from their centroid
  // m, from the centroid to the nearest return outside the segment among the kContextReturns returns on
  // either side (capped at kMaxJump): a leg stands in free space, with at most the other leg close by
  kNearestReturn,
  // m, the same but only counting returns farther than kClearanceFrom: the free space beyond the other leg
  kClearance,
  kCount
};

inline constexpr std::size_t kLegFeatureCount = static_cast<std::size_t>(LegFeature::kCount);
inline constexpr double kMaxFittedRadius = 1.0;
inline constexpr double kMaxJump = 2.0;
inline constexpr std::size_t kContextReturns = 60;
inline constexpr double kClearanceFrom = 0.4;

using LegFeatures = std::array<float, kLegFeatureCount>;

// Names as written in the model file, in enum order.
inline constexpr std::array<std::string_view, kLegFeatureCount> kLegFeatureNames = {
    "point_count", "width",           "linearity",           "circularity",
    "radius",      "boundary_length", "boundary_regularity", "mean_curvature",
    "arc_mean",    "arc_std",         "jump_before",         "jump_after",
    "range",       "spread",          "nearest_return",      "clearance"};

}  // namespace robogame::perception
