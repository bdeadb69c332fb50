#pragma once
// The learnt leg classifier: boosted regression trees of fixed depth over LegFeatures, summed into the
// log-odds that a segment is a leg. Trained offline (robogame-tool legs train, docs/perception.md), loaded
// from its versioned file by app code (app/leg_model), evaluated here with fixed-size arrays: no allocation,
// a fixed number of comparisons per tree.

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/perception/leg_features.hpp"

namespace robogame::perception {

inline constexpr int kLegTreeDepth = 5;
inline constexpr std::size_t kLegTreeSplits = (1U << kLegTreeDepth) - 1;  // 7 inner nodes per tree
inline constexpr std::size_t kLegTreeLeaves = 1U << kLegTreeDepth;        // 8 leaves
inline constexpr std::size_t kMaxLegTrees = 256;

// A complete binary tree in breadth-first order: inner node k has children 2k+1 (feature value <=
// threshold) and 2k+2 (greater). A node that does not split has threshold +inf (every sample goes left).
struct LegTree {
  std::array<std::uint8_t, kLegTreeSplits> feature{};
  std::array<float, kLegTreeSplits> threshold{};
  std::array<float, kLegTreeLeaves> leaf{};  // log-odds contributions
};

struct LegModel {
  float bias = 0.0F;  // log-odds before any tree
  std::uint16_t tree_count = 0;
  std::array<LegTree, kMaxLegTrees> trees{};
  // What the model was trained for, from its file (carried for logs and checks).
  std::uint32_t version = 0;

  bool empty() const { return tree_count == 0; }
};

// Log-odds that the features belong to a leg (0 = even odds). An empty model gives 0.
double leg_log_odds(const LegModel& model, const LegFeatures& features);

// The probability from log-odds, 1 / (1 + exp(-x)).
double probability_of(double log_odds);

}  // namespace robogame::perception
