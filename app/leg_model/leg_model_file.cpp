#include "app/leg_model/leg_model_file.hpp"

#include "app/files/regular_file.hpp"

#include <charconv>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <vector>

namespace robogame::leg_model {
namespace {

constexpr std::string_view kHeader = "robogame-leg-model";

// Splits on spaces (one or more).
std::vector<std::string_view> words_of(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) {
      ++i;
    }
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t') {
      ++j;
    }
    if (j > i) {
      words.push_back(line.substr(i, j - i));
    }
    i = j;
  }
  return words;
}

bool to_float(std::string_view word, float& out) {
  if (word == "inf") {
    out = std::numeric_limits<float>::infinity();
    return true;
  }
  const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), out);
  return ec == std::errc() && end == word.data() + word.size() && std::isfinite(out);
}

bool to_unsigned(std::string_view word, unsigned long long& out, int base = 10) {
  const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), out, base);
  return ec == std::errc() && end == word.data() + word.size();
}

std::string hex64(std::uint64_t value) {
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016" PRIx64, value);
  return buffer;
}

}  // namespace

std::uint64_t fnv1a64(std::string_view bytes) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (const char c : bytes) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

bool parse_leg_model(std::string_view text, std::string_view origin, perception::LegModel& out,
                     std::string& error) {
  auto fail = [&](int line, const std::string& what) {
    error = std::string(origin) + ":" + std::to_string(line) + ": " + what;
    return false;
  };
  // The checksum line is the last non-empty line; it covers every byte before it.
  std::size_t end = text.size();
  while (end > 0 && (text[end - 1] == '\n' || text[end - 1] == '\r')) {
    --end;
  }
  const std::size_t last_start = text.rfind('\n', end == 0 ? 0 : end - 1);
  const std::size_t checksum_at = last_start == std::string_view::npos ? 0 : last_start + 1;
  const std::string_view checksum_line = text.substr(checksum_at, end - checksum_at);
  const std::string_view body = text.substr(0, checksum_at);
  int lines_in_body = 0;
  for (const char c : body) {
    lines_in_body += c == '\n' ? 1 : 0;
  }
  const std::vector<std::string_view> checksum_words = words_of(checksum_line);
  if (checksum_words.size() != 2 || checksum_words[0] != "checksum") {
    return fail(lines_in_body + 1,
                "the last line must be 'checksum HEX' (the file is cut short or not a leg model)");
  }
  unsigned long long written = 0;
  if (!to_unsigned(checksum_words[1], written, 16)) {
    return fail(lines_in_body + 1, "checksum '" + std::string(checksum_words[1]) + "' is not hexadecimal");
  }
  const std::uint64_t computed = fnv1a64(body);
  if (computed != written) {
    return fail(lines_in_body + 1, "checksum mismatch: the file says " + std::string(checksum_words[1]) +
                                       ", its contents give " + hex64(computed) +
                                       " (changed or damaged; write it again with robogame-tool legs train)");
  }

  auto model = std::make_unique<perception::LegModel>();
  bool have_header = false;
  bool have_features = false;
  bool have_bias = false;
  long declared_trees = -1;
  std::size_t pos = 0;
  int line_number = 0;
  while (pos < body.size()) {
    const std::size_t nl = body.find('\n', pos);
    std::string_view line = body.substr(pos, (nl == std::string_view::npos ? body.size() : nl) - pos);
    pos = nl == std::string_view::npos ? body.size() : nl + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') {
      line.remove_suffix(1);
    }
    const std::vector<std::string_view> w = words_of(line);
    if (w.empty() || w[0].front() == '#') {
      continue;
    }
    if (!have_header) {
      unsigned long long version = 0;
      if (w.size() != 2 || w[0] != kHeader || !to_unsigned(w[1], version)) {
        return fail(line_number, "expected 'robogame-leg-model VERSION' first");
      }
      if (version != kFormatVersion) {
        return fail(line_number, "format version " + std::string(w[1]) + " is not the " +
                                     std::to_string(kFormatVersion) + " this build reads");
      }
      model->version = static_cast<std::uint32_t>(version);
      have_header = true;
    } else if (w[0] == "features") {
      std::string expected;
      for (const std::string_view name : perception::kLegFeatureNames) {
        expected += " " + std::string(name);
      }
      std::string got;
      for (std::size_t k = 1; k < w.size(); ++k) {
        got += " " + std::string(w[k]);
      }
      if (got != expected) {
        return fail(line_number,
                    "features differ from this build's: the file has" + got + "; expected" + expected);
      }
      have_features = true;
    } else if (w[0] == "bias") {
      if (w.size() != 2 || !to_float(w[1], model->bias) || !std::isfinite(model->bias)) {
        return fail(line_number, "expected 'bias NUMBER'");
      }
      have_bias = true;
    } else if (w[0] == "trees") {
      unsigned long long count = 0;
      if (w.size() != 2 || !to_unsigned(w[1], count) || count == 0 || count > perception::kMaxLegTrees) {
        return fail(line_number,
                    "expected 'trees N' with 1 <= N <= " + std::to_string(perception::kMaxLegTrees));
      }
      declared_trees = static_cast<long>(count);
    } else if (w[0] == "tree") {
      const std::size_t expected_words = 1 + 2 * perception::kLegTreeSplits + perception::kLegTreeLeaves;
      if (w.size() != expected_words) {
        return fail(line_number, "a tree line has " + std::to_string(expected_words - 1) +
                                     " values, this one " + std::to_string(w.size() - 1));
      }
      if (declared_trees < 0 || model->tree_count >= declared_trees) {
        return fail(line_number, "more tree lines than 'trees' declares (or 'trees' missing before them)");
      }
      perception::LegTree& tree = model->trees[model->tree_count];
      for (std::size_t k = 0; k < perception::kLegTreeSplits; ++k) {
        unsigned long long feature = 0;
        if (!to_unsigned(w[1 + 2 * k], feature) || feature >= perception::kLegFeatureCount) {
          return fail(line_number, "feature index '" + std::string(w[1 + 2 * k]) + "' is not 0.." +
                                       std::to_string(perception::kLegFeatureCount - 1));
        }
        tree.feature[k] = static_cast<std::uint8_t>(feature);
        if (!to_float(w[2 + 2 * k], tree.threshold[k])) {
          return fail(line_number, "threshold '" + std::string(w[2 + 2 * k]) + "' is not a number");
        }
      }
      for (std::size_t k = 0; k < perception::kLegTreeLeaves; ++k) {
        const std::string_view word = w[1 + 2 * perception::kLegTreeSplits + k];
        if (!to_float(word, tree.leaf[k]) || !std::isfinite(tree.leaf[k])) {
          return fail(line_number, "leaf value '" + std::string(word) + "' is not a finite number");
        }
      }
      ++model->tree_count;
    } else {
      return fail(line_number, "unknown item '" + std::string(w[0]) + "'");
    }
  }
  if (!have_header || !have_features || !have_bias || declared_trees < 0) {
    return fail(line_number, "incomplete model: it needs the header, 'features', 'bias' and 'trees' lines");
  }
  if (model->tree_count != declared_trees) {
    return fail(line_number, "'trees' declares " + std::to_string(declared_trees) + " trees, the file has " +
                                 std::to_string(model->tree_count));
  }
  out = *model;
  return true;
}

bool load_leg_model(const std::string& path, perception::LegModel& out, std::string& error) {
  std::string text;
  std::string why;
  if (!files::read_regular_file(path, "leg model", files::kMaxLegModelBytes, text, why)) {
    error = "cannot read leg model " + path + ": " + why;
    return false;
  }
  return parse_leg_model(text, path, out, error);
}

bool resolve_leg_model(const std::string& spec, perception::LegModel& storage,
                       const perception::LegModel*& out, std::string& error) {
  if (spec == "builtin") {
    out = &builtin_leg_model();
    return true;
  }
  if (spec == "none") {
    out = nullptr;
    return true;
  }
  if (!load_leg_model(spec, storage, error)) {
    return false;
  }
  out = &storage;
  return true;
}

std::string format_leg_model(const perception::LegModel& model, std::string_view comment) {
  std::string text;
  char number[32];
  auto append_float = [&](float value) {
    if (std::isinf(value)) {
      text += " inf";
      return;
    }
    std::snprintf(number, sizeof number, " %.9g", static_cast<double>(value));
    text += number;
  };
  std::size_t start = 0;
  while (start < comment.size()) {
    const std::size_t nl = comment.find('\n', start);
    const std::size_t stop = nl == std::string_view::npos ? comment.size() : nl;
    text += "# " + std::string(comment.substr(start, stop - start)) + "\n";
    start = stop + 1;
  }
  text += std::string(kHeader) + " " + std::to_string(kFormatVersion) + "\n";
  text += "features";
  for (const std::string_view name : perception::kLegFeatureNames) {
    text += " " + std::string(name);
  }
  text += "\nbias";
  append_float(model.bias);
  text += "\ntrees " + std::to_string(model.tree_count) + "\n";
  for (std::size_t t = 0; t < model.tree_count; ++t) {
    const perception::LegTree& tree = model.trees[t];
    text += "tree";
    for (std::size_t k = 0; k < perception::kLegTreeSplits; ++k) {
      text += " " + std::to_string(tree.feature[k]);
      append_float(tree.threshold[k]);
    }
    for (std::size_t k = 0; k < perception::kLegTreeLeaves; ++k) {
      append_float(tree.leaf[k]);
    }
    text += "\n";
  }
  text += "checksum " + hex64(fnv1a64(text)) + "\n";
  return text;
}

}  // namespace robogame::leg_model
