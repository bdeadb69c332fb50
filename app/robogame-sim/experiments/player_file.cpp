#include "app/robogame-sim/experiments/player_file.hpp"

#include "app/config/config_reader.hpp"

namespace robogame::sim {
namespace {

SkillParts read_player(config::ConfigSection s) {
  SkillParts p = parts_at(s.number("skill", 0.5, 0.0, 1.0));
  p.walking_speed = s.number("walking_speed", p.walking_speed, 0.05, 3.0);
  p.reaction_time = s.number("reaction_time", p.reaction_time, 0.0, 5.0);
  p.reach_m = s.number("reach_m", p.reach_m, 0.1, 1.5);
  p.persistence = s.number("persistence", p.persistence, 0.0, 1.0);
  p.effort_m = s.number("effort_m", p.effort_m, 0.05, kUnlimitedEffortM);
  p.effort_spread = s.number("effort_spread", p.effort_spread, 0.0, 3.0);
  p.periods_needed = s.number("periods_needed", p.periods_needed, 0.0, 100.0);
  p.handback_spread = s.number("handback_spread", p.handback_spread, 0.0, 3.0);
  p.pickup_s = s.number("pickup_s", p.pickup_s, 0.0, 30.0);
  p.sideways = s.boolean("sideways", p.sideways);
  p.waits = s.boolean("waits", p.waits);
  return p;
}

}  // namespace

bool load_player_file(const std::string& path, const std::string& name, SkillParts& out,
                      std::vector<std::string>& errors) {
  std::vector<config::ConfigError> problems;
  std::string text;
  toml::table root;
  bool found = false;
  if (config::read_document(path, "the player file", text, problems) &&
      config::parse_document(text, path, root, problems)) {
    config::ConfigReader reader(root);
    config::ConfigSection players = reader.section("player");
    if (const toml::table* table = root["player"].as_table()) {
      for (const auto& [key, node] : *table) {
        const std::string player(key.str());
        if (!node.is_table()) {
          players.error(player, "must be a table [player." + player + "] of skill parts");
          continue;
        }
        const SkillParts parts = read_player(players.section(player));
        if (player == name) {
          out = parts;
          found = true;
        }
      }
    }
    reader.finish();
    problems.insert(problems.end(), reader.errors().begin(), reader.errors().end());
  }
  for (const config::ConfigError& e : problems) {
    errors.push_back(config::format_error(path, e));
  }
  if (problems.empty() && !found) {
    errors.push_back(path + ": player." + name + ": no such table (the players are [player.NAME] tables)");
  }
  return problems.empty() && found;
}

}  // namespace robogame::sim
