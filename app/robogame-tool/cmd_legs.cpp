// robogame-tool legs: trains the leg classifier, evaluates it recording by recording, checks a model file.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/leg_model/leg_model_file.hpp"
#include "app/leg_training/boosting.hpp"
#include "app/leg_training/dataset.hpp"
#include "app/robogame-tool/command.hpp"

namespace robogame::tool {
namespace {

constexpr const char* kUsage =
    "usage: robogame-tool legs train --out MODEL [--data DIR] [--sim DIR]... [--exclude NAME]... [--trees "
    "N]\n"
    "       robogame-tool legs evaluate [--data DIR] [--sim DIR]... [--trees N]\n"
    "       robogame-tool legs dump --out CSV [--data DIR] [--sim DIR]...\n"
    "       robogame-tool legs check MODEL\n"
    "  train     learns the leg classifier from the labelled recordings of DIR (default test/data/laser:\n"
    "            legs_positive_*, legs_negative_2_*, general_tracking_moving_1) and of each --sim folder\n"
    "            (written by robogame-sim record), leaving out the recordings named by --exclude, and\n"
    "            writes the model file (config/leg_model.txt is the shipped one; scripts/train-legs).\n"
    "  evaluate  trains without each recording in turn and tests on it: candidates, recall, precision.\n"
    "  dump      writes every labelled candidate: recording,scan,leg,x,y and the features, one per line.\n"
    "  check     loads a model file and reports it (exit 2 when it is missing or wrong).\n";

struct Options {
  std::string out;
  std::string data = "test/data/laser";
  std::vector<std::string> sims;
  std::set<std::string> excluded;
  leg_training::BoostingParams boosting;
};

int usage_error(const std::string& what) {
  std::fprintf(stderr, "legs: %s\n%s", what.c_str(), kUsage);
  return 2;
}

// Parses the options after the subcommand. Returns -1 when they are fine, else the exit code.
int parse(std::span<const std::string_view> args, Options& o) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    if (a == "-h" || a == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (i + 1 >= args.size()) {
      return usage_error("option '" + std::string(a) + "' needs a value");
    }
    const std::string value(args[++i]);
    if (a == "--out") {
      o.out = value;
    } else if (a == "--data") {
      o.data = value;
    } else if (a == "--sim") {
      o.sims.push_back(value);
    } else if (a == "--exclude") {
      o.excluded.insert(value);
    } else if (a == "--trees") {
      try {
        o.boosting.trees = std::stoi(value);
      } catch (const std::exception&) {
        o.boosting.trees = 0;
      }
      if (o.boosting.trees < 1 || o.boosting.trees > static_cast<int>(perception::kMaxLegTrees)) {
        return usage_error("--trees must be 1.." + std::to_string(perception::kMaxLegTrees));
      }
    } else {
      return usage_error("unknown option '" + std::string(a) + "'");
    }
  }
  return -1;
}

std::vector<leg_training::RecordingSpec> recordings_of(const Options& o) {
  std::vector<leg_training::RecordingSpec> specs = leg_training::standard_recordings(o.data);
  for (const std::string& folder : o.sims) {
    specs.push_back(leg_training::simulated_recording(folder));
  }
  return specs;
}

std::vector<leg_training::Sample> samples_without(const leg_training::Dataset& data,
                                                  const std::set<std::size_t>& left_out) {
  std::vector<leg_training::Sample> samples;
  samples.reserve(data.candidates.size());
  for (const leg_training::LabelledCandidate& c : data.candidates) {
    if (left_out.count(c.recording) == 0) {
      samples.push_back(c.sample);
    }
  }
  return samples;
}

int run_train(const Options& o) {
  if (o.out.empty()) {
    return usage_error("train needs --out MODEL");
  }
  std::vector<leg_training::RecordingSpec> specs = recordings_of(o);
  std::set<std::string> unknown = o.excluded;
  std::vector<leg_training::RecordingSpec> used;
  for (const leg_training::RecordingSpec& s : specs) {
    if (unknown.erase(s.name) == 0) {
      used.push_back(s);
    }
  }
  if (!unknown.empty()) {
    return usage_error("--exclude names no recording: " + *unknown.begin());
  }
  std::fprintf(stderr, "legs: reading %zu recordings\n", used.size());
  const leg_training::Dataset data = leg_training::build_dataset(used, perception::Params{}, {}, true);
  const std::vector<leg_training::Sample> samples = samples_without(data, {});
  std::size_t legs = 0;
  for (const leg_training::Sample& s : samples) {
    legs += s.leg ? 1 : 0;
  }
  std::fprintf(stderr, "legs: training %d trees on %zu legs and %zu non-legs\n", o.boosting.trees, legs,
               samples.size() - legs);
  const perception::LegModel model = leg_training::train_leg_model(samples, o.boosting);
  std::string comment =
      "Leg classifier of robogame (docs/perception.md), written by robogame-tool legs train.\n";
  comment += "Trained on " + std::to_string(legs) + " legs and " + std::to_string(samples.size() - legs) +
             " non-legs of:";
  for (const leg_training::RecordingSpec& s : used) {
    comment += " " + s.name;
  }
  comment += "\n" + std::to_string(o.boosting.trees) + " trees of depth " +
             std::to_string(perception::kLegTreeDepth) + ", learning rate " +
             std::to_string(o.boosting.learning_rate).substr(0, 4);
  const std::string text = leg_model::format_leg_model(model, comment);
  std::ofstream file(o.out, std::ios::binary | std::ios::trunc);
  file << text;
  file.close();
  if (!file) {
    std::fprintf(stderr, "legs: cannot write '%s'\n", o.out.c_str());
    return 1;
  }
  std::fprintf(stderr, "legs: wrote %s (%zu bytes)\n", o.out.c_str(), text.size());
  return 0;
}

int run_evaluate(const Options& o) {
  const std::vector<leg_training::RecordingSpec> specs = recordings_of(o);
  std::fprintf(stderr, "legs: reading %zu recordings\n", specs.size());
  const leg_training::Dataset data = leg_training::build_dataset(specs, perception::Params{}, {}, true);
  std::printf("%-28s %7s %7s %8s %9s %10s %11s %10s\n", "held-out recording", "legs", "others", "recall",
              "precision", "false/scan", "recall@0.9", "false@0.9");
  for (std::size_t r = 0; r < specs.size(); ++r) {
    const perception::LegModel model = leg_training::train_leg_model(samples_without(data, {r}), o.boosting);
    std::size_t tp = 0, fn = 0, fp = 0, tn = 0, tp_sure = 0, fp_sure = 0;
    const double sure = std::log(0.9 / 0.1);
    for (const leg_training::LabelledCandidate& c : data.candidates) {
      if (c.recording != r) {
        continue;
      }
      const double log_odds = perception::leg_log_odds(model, c.sample.features);
      const bool said_leg = log_odds >= 0.0;
      (c.sample.leg ? tp_sure : fp_sure) += log_odds >= sure ? 1 : 0;
      if (c.sample.leg) {
        (said_leg ? tp : fn) += 1;
      } else {
        (said_leg ? fp : tn) += 1;
      }
    }
    const leg_training::RecordingCounts& k = data.counts[r];
    char recall[16] = "-";
    char precision[16] = "-";
    if (tp + fn > 0) {
      std::snprintf(recall, sizeof recall, "%.3f", static_cast<double>(tp) / static_cast<double>(tp + fn));
    }
    if (tp + fp > 0 && k.non_legs > 0 && k.legs > 0) {
      std::snprintf(precision, sizeof precision, "%.3f",
                    static_cast<double>(tp) / static_cast<double>(tp + fp));
    }
    const double scans = static_cast<double>(std::max<std::size_t>(k.scans, 1));
    std::printf("%-28s %7zu %7zu %8s %9s %10.3f %11.3f %10.3f\n", specs[r].name.c_str(), k.legs, k.non_legs,
                recall, precision, static_cast<double>(fp) / scans,
                static_cast<double>(tp_sure) / static_cast<double>(std::max<std::size_t>(tp + fn, 1)),
                static_cast<double>(fp_sure) / scans);
    std::fflush(stdout);
  }
  return 0;
}

int run_dump(const Options& o) {
  if (o.out.empty()) {
    return usage_error("dump needs --out CSV");
  }
  const leg_training::Dataset data =
      leg_training::build_dataset(recordings_of(o), perception::Params{}, {}, true);
  std::FILE* out = std::fopen(o.out.c_str(), "w");
  if (out == nullptr) {
    std::fprintf(stderr, "legs: cannot write '%s'\n", o.out.c_str());
    return 1;
  }
  std::fprintf(out, "recording,scan,leg,x,y");
  for (const std::string_view name : perception::kLegFeatureNames) {
    std::fprintf(out, ",%.*s", static_cast<int>(name.size()), name.data());
  }
  std::fprintf(out, "\n");
  for (const leg_training::LabelledCandidate& c : data.candidates) {
    std::fprintf(out, "%s,%zu,%d,%.4f,%.4f", data.recordings[c.recording].name.c_str(), c.scan,
                 c.sample.leg ? 1 : 0, c.position.x, c.position.y);
    for (const float f : c.sample.features) {
      std::fprintf(out, ",%.5g", static_cast<double>(f));
    }
    std::fprintf(out, "\n");
  }
  if (std::fclose(out) != 0) {
    std::fprintf(stderr, "legs: writing '%s' failed\n", o.out.c_str());
    return 1;
  }
  return 0;
}

int run_check(std::span<const std::string_view> args) {
  if (args.size() != 1) {
    return usage_error("check needs one MODEL file");
  }
  auto model = std::make_unique<perception::LegModel>();
  std::string error;
  if (!leg_model::load_leg_model(std::string(args[0]), *model, error)) {
    std::fprintf(stderr, "legs: %s\n", error.c_str());
    return 2;
  }
  std::printf("%.*s: leg model format %u, %u trees of depth %d, bias %.3f\n",
              static_cast<int>(args[0].size()), args[0].data(), model->version, model->tree_count,
              perception::kLegTreeDepth, static_cast<double>(model->bias));
  return 0;
}

int run_legs(std::span<const std::string_view> args) {
  if (args.empty()) {
    return usage_error("a subcommand is needed: train, evaluate or check");
  }
  if (args[0] == "-h" || args[0] == "--help") {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (args[0] == "check") {
    return run_check(args.subspan(1));
  }
  Options o;
  const int parsed = parse(args.subspan(1), o);
  if (parsed >= 0) {
    return parsed;
  }
  try {
    if (args[0] == "train") {
      return run_train(o);
    }
    if (args[0] == "evaluate") {
      return run_evaluate(o);
    }
    if (args[0] == "dump") {
      return run_dump(o);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "legs: %s\n", e.what());
    return 1;
  }
  return usage_error("unknown subcommand '" + std::string(args[0]) + "'");
}

const CommandRegistration kRegistration{
    {"legs", "train, evaluate or check the leg classifier (config/leg_model.txt)", run_legs}};

}  // namespace
}  // namespace robogame::tool
