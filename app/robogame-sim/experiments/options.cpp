#include "app/robogame-sim/experiments/options.hpp"

#include "app/config/config.hpp"
#include "app/face/face_file.hpp"
#include "app/leg_model/leg_model_file.hpp"

#include <charconv>
#include <cmath>

namespace robogame::sim {
namespace {

bool to_double(const std::string& s, double& v) {
  try {
    std::size_t used = 0;
    v = std::stod(s, &used);
    return used == s.size() && std::isfinite(v);
  } catch (...) {
    return false;
  }
}

template <typename T>
bool to_int(const std::string& s, T& v) {
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && p == s.data() + s.size();
}

}  // namespace

std::string usage() {
  return "usage: robogame-sim COMMAND [options]\n"
         "commands:\n"
         "  play           one player plays a session (default: improving player, 10 games), live status\n"
         "  train          4.1: trains an empty case base (--player unskilled|skilled)\n"
         "  adapt          4.2: skilled player on the unskilled base and the reverse\n"
         "  trajectories   4.3: one game against each trained base\n"
         "  learning-rate  4.4: 50 scripted games for L = 0, 20, ..., 100\n"
         "  field          figures 3 and 4: the potential field at --psi X\n"
         "  all            every experiment above into one folder\n"
         "  safety         the safety sweep: --games N across scenes, players and bystanders (default 100)\n"
         "  record         a labelled laser recording (scans.csv, gt.csv, odometry.csv) into --out\n"
         "options:\n"
         "  --out DIR          where data files and figures go (default sim-out)\n"
         "  --seed N           random seed (default 1); every run is the same for a seed\n"
         "  --scene FILE       scene file (default: the built-in lab, as config/scenes/lab.toml)\n"
         "  --player NAME      unskilled, skilled, improving, declining, sideways, schedule, waiting\n"
         "  --games N          games to play (each command has its default)\n"
         "  --seeds N          learning-rate: runs per L from --seed on, averaged (default 5)\n"
         "  --db PATH          play: keep the case base and game history in this SQLite file\n"
         "  --psi X            field: PSI in [0, 1]\n"
         "  --learning-rate L  0..100 (default 40, or the --config file's)\n"
         "  --config FILE      the game core's parameters from a robogame.toml (default: built-in)\n"
         "  --scale F          experiment sizes times F, 0 < F <= 1 (reduced runs)\n"
         "  --scenario NAME    record: lab (default), approach, driving, empty, standing, following,\n"
         "                     waiting\n"
         "  --duration S       record: seconds recorded (default 60)\n"
         "  --quiet            no live status lines\n"
         "  --no-figures       data files only\n";
}

std::optional<Options> parse_options(const std::vector<std::string>& args, std::string& error) {
  Options o;
  if (args.empty()) {
    error = "no command given";
    return std::nullopt;
  }
  o.command = args[0];
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](std::string& v) {
      if (i + 1 >= args.size()) {
        error = a + " needs a value";
        return false;
      }
      v = args[++i];
      return true;
    };
    std::string v;
    if (a == "--quiet") {
      o.quiet = true;
    } else if (a == "--no-figures") {
      o.no_figures = true;
    } else if (a == "--out") {
      if (!value(o.out))
        return std::nullopt;
    } else if (a == "--scene") {
      if (!value(o.scene))
        return std::nullopt;
    } else if (a == "--config") {
      if (!value(o.config))
        return std::nullopt;
    } else if (a == "--db") {
      if (!value(o.db))
        return std::nullopt;
    } else if (a == "--seed") {
      if (!value(v))
        return std::nullopt;
      if (!to_int(v, o.seed)) {
        error = "--seed: '" + v + "' is not a non-negative integer";
        return std::nullopt;
      }
    } else if (a == "--games") {
      if (!value(v))
        return std::nullopt;
      int g = 0;
      if (!to_int(v, g) || g < 1 || g > 100000) {
        error = "--games: '" + v + "' is not an integer from 1 to 100000";
        return std::nullopt;
      }
      o.games = g;
    } else if (a == "--seeds") {
      if (!value(v))
        return std::nullopt;
      int n = 0;
      if (!to_int(v, n) || n < 1 || n > 1000) {
        error = "--seeds: '" + v + "' is not an integer from 1 to 1000";
        return std::nullopt;
      }
      o.seeds = n;
    } else if (a == "--learning-rate") {
      if (!value(v))
        return std::nullopt;
      if (!to_int(v, o.learning_rate) || o.learning_rate < 0 || o.learning_rate > 100) {
        error = "--learning-rate: '" + v + "' is not an integer from 0 to 100";
        return std::nullopt;
      }
      o.learning_rate_given = true;
    } else if (a == "--psi") {
      if (!value(v))
        return std::nullopt;
      if (!to_double(v, o.psi) || o.psi < 0.0 || o.psi > 1.0) {
        error = "--psi: '" + v + "' is not a number from 0 to 1";
        return std::nullopt;
      }
    } else if (a == "--scale") {
      if (!value(v))
        return std::nullopt;
      if (!to_double(v, o.scale) || o.scale <= 0.0 || o.scale > 1.0) {
        error = "--scale: '" + v + "' is not a number in (0, 1]";
        return std::nullopt;
      }
    } else if (a == "--scenario") {
      if (!value(o.scenario))
        return std::nullopt;
    } else if (a == "--duration") {
      if (!value(v))
        return std::nullopt;
      if (!to_double(v, o.duration_s) || o.duration_s <= 0.0 || o.duration_s > 3600.0) {
        error = "--duration: '" + v + "' is not a number of seconds in (0, 3600]";
        return std::nullopt;
      }
    } else if (a == "--player") {
      if (!value(v))
        return std::nullopt;
      o.player = parse_preset(v);
      if (!o.player) {
        error = "--player: '" + v +
                "' is not one of unskilled, skilled, improving, declining, sideways, schedule, waiting";
        return std::nullopt;
      }
    } else {
      error = "unknown option '" + a + "'";
      return std::nullopt;
    }
  }
  return o;
}

namespace {

// The head's face file into the controller's table: the built-in copy, or [head] frames of --config.
bool load_face(const std::string& frames, Options& opts, std::vector<std::string>& errors) {
  const auto face_errors = face_file::load_face_file(frames, opts.controller.face);
  for (const auto& e : face_errors) {
    errors.push_back(face_file::format_error(frames.empty() ? face_file::kBuiltinName : frames, e));
  }
  return face_errors.empty();
}

}  // namespace

bool apply_config_file(Options& opts, std::vector<std::string>& errors) {
  if (opts.config.empty()) {
    return load_face("", opts, errors);
  }
  const config::LoadResult r = config::load_config_file(opts.config);
  for (const config::ConfigError& e : r.errors) {
    errors.push_back(config::format_error(opts.config, e));
  }
  if (!r.ok()) {
    return false;
  }
  opts.controller = r.config.controller;
  // The classifier of [perception] leg_model; the file's model lives as long as the process.
  static perception::LegModel leg_model_storage;
  std::string model_error;
  if (r.config.leg_model == "none") {
    errors.push_back(opts.config +
                     ": perception.leg_model: none is for robogame-tool track --leg-model none; "
                     "the simulator plays with a classifier (builtin or a file)");
    return false;
  }
  if (!leg_model::resolve_leg_model(r.config.leg_model, leg_model_storage,
                                    opts.controller.perception.leg_model, model_error)) {
    errors.push_back(opts.config + ": perception.leg_model: " + model_error);
    return false;
  }
  if (!load_face(r.config.head.frames, opts, errors)) {
    return false;
  }
  if (!opts.learning_rate_given) {
    opts.learning_rate = r.config.controller.game.learning_rate;
  }
  return true;
}

}  // namespace robogame::sim
