#pragma once
// Player models defined in a file (robogame-sim --player-file FILE --player NAME): one TOML table per
// player, [player.NAME], each key a part of SkillParts (sim/player.hpp), all optional:
//
//   [player.slow_walker]
//   skill = 0.3              # the parts start from parts_at(skill) (default 0.5)
//   walking_speed = 0.35     # m/s, 0.05 to 3
//   reaction_time = 0.9      # s, 0 to 5
//   reach_m = 0.4            # m, 0.1 to 1.5
//   persistence = 0.5        # 0 to 1
//   effort_m = 0.8           # median walking per evaluation period, m, 0.05 to 1000 (1000: no limit)
//   effort_spread = 0.7      # standard deviation of its logarithm, 0 to 3
//   periods_needed = 1.5     # median hand-back time in evaluation periods, 0 to 100
//   handback_spread = 0.6    # standard deviation of its logarithm, 0 to 3
//   pickup_s = 2.0           # s at the cup, 0 to 30
//   sideways = false
//   waits = false

#include <string>
#include <vector>

#include "app/robogame-sim/sim/player.hpp"

namespace robogame::sim {

// Reads every [player.*] table of `path` (so that a mistake in any is reported) and returns the parts of
// [player.NAME] in `out`. Returns true when the file is valid and names that player; otherwise false with
// one "FILE:LINE: key: problem" line per error in `errors`.
bool load_player_file(const std::string& path, const std::string& name, SkillParts& out,
                      std::vector<std::string>& errors);

}  // namespace robogame::sim
