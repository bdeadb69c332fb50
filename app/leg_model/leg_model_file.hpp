#pragma once
// The leg classifier's file (config/leg_model.txt): a versioned text file with the feature names, the
// boosted trees and an FNV-1a 64 checksum of everything above its last line. The service loads it at start
// ([perception] leg_model); the simulator, robogame-tool and the tests use the copy built into them from
// the same file (builtin_leg_model). Writing is for the trainer (robogame-tool legs train).
//
// Layout, one item per line ('#' lines are comments, covered by the checksum like the rest):
//   robogame-leg-model 1
//   features point_count width ...          (exactly this build's kLegFeatureNames, in order)
//   bias -1.25
//   trees 120
//   tree f0 t0 f1 t1 ... f6 t6 leaf0 ... leaf7    (one line per tree; 'inf' for a node that does not split)
//   checksum 0123456789abcdef

#include <cstdint>
#include <string>
#include <string_view>

#include "firmware/perception/leg_model.hpp"

namespace robogame::leg_model {

inline constexpr std::uint32_t kFormatVersion = 1;

// FNV-1a, 64 bit.
std::uint64_t fnv1a64(std::string_view bytes);

// Parses the text of a model file. `origin` names it in errors ("FILE:LINE: what is wrong"). Returns false
// with `error` set on any problem: wrong header or version, feature names that differ from this build's,
// a bad number, a feature index out of range, a tree count above kMaxLegTrees or different from the tree
// lines, a missing or wrong checksum. `out` is only written on success.
bool parse_leg_model(std::string_view text, std::string_view origin, perception::LegModel& out,
                     std::string& error);

// Reads and parses the file at `path` (a regular file of at most files::kMaxLegModelBytes). Errors as
// parse_leg_model, or "cannot read leg model PATH: reason".
bool load_leg_model(const std::string& path, perception::LegModel& out, std::string& error);

// The text of a model file for `model`, with `comment` lines (each prefixed with "# ") and the checksum.
std::string format_leg_model(const perception::LegModel& model, std::string_view comment);

// The model named by a [perception] leg_model value: "builtin" (builtin_leg_model()), "none" (nullptr: the
// hand-written leg tests) or a file path, loaded into `storage`. Returns false with `error` set (as
// load_leg_model) when the file is missing or wrong; `out` is set only on success.
bool resolve_leg_model(const std::string& spec, perception::LegModel& storage,
                       const perception::LegModel*& out, std::string& error);

// The model built into this binary from config/leg_model.txt (parsed once, on first use). Never empty:
// the build fails when the shipped file does not parse.
const perception::LegModel& builtin_leg_model();
// Its checksum as written in the file, for logs.
std::string_view builtin_leg_model_checksum();

}  // namespace robogame::leg_model
