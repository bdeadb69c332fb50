#include "firmware/perception/leg_model.hpp"

#include <cmath>

namespace robogame::perception {

double leg_log_odds(const LegModel& model, const LegFeatures& features) {
  double sum = model.bias;
  for (std::size_t t = 0; t < model.tree_count; ++t) {
    const LegTree& tree = model.trees[t];
    std::size_t node = 0;
    for (int level = 0; level < kLegTreeDepth; ++level) {
      const bool right = features[tree.feature[node]] > tree.threshold[node];
      node = 2 * node + (right ? 2 : 1);
    }
    sum += tree.leaf[node - kLegTreeSplits];
  }
  return sum;
}

double probability_of(double log_odds) {
  return 1.0 / (1.0 + std::exp(-log_odds));
}

}  // namespace robogame::perception
