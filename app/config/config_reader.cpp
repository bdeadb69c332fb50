#include "app/config/config_reader.hpp"

#include "app/files/regular_file.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace robogame::config {
namespace {

std::uint32_t line_of(const toml::node* node) {
  return node != nullptr ? static_cast<std::uint32_t>(node->source().begin.line) : 0U;
}

std::string type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    default:
      return "a date or time";
  }
}

std::string number_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

bool parse_document(std::string_view toml_text, std::string_view source_name, toml::table& root,
                    std::vector<ConfigError>& errors) {
  try {
    // Debian's toml++ is built with exceptions: a syntax error arrives as parse_error.
    root = toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& err) {
    errors.push_back(
        {"<syntax>", std::string(err.description()), static_cast<std::uint32_t>(err.source().begin.line)});
    return false;
  }
  return true;
}

bool read_document(const std::string& path, std::string_view what, std::string& text,
                   std::vector<ConfigError>& errors) {
  std::string error;
  if (!files::read_regular_file(path, what, files::kMaxConfigBytes, text, error)) {
    errors.push_back({"<file>", std::move(error), 0});
    return false;
  }
  return true;
}

std::string format_error(std::string_view file, const ConfigError& error) {
  // Appended piece by piece: GCC 12 at -O3 reports a false -Wrestrict for `":" + std::to_string(...)`.
  std::string out(file);
  if (error.line > 0) {
    out += ':';
    out += std::to_string(error.line);
  }
  out += ": ";
  out += error.key;
  out += ": ";
  out += error.message;
  return out;
}

ConfigSection::ConfigSection(ConfigReader& reader, const toml::table* table, std::string path)
    : reader_(&reader), table_(table), path_(std::move(path)) {}

std::string ConfigSection::full_key(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

bool ConfigSection::has(std::string_view key) const {
  return table_ != nullptr && table_->contains(key);
}

const toml::node* ConfigSection::lookup(std::string_view key) {
  if (table_ == nullptr) {
    return nullptr;
  }
  const toml::node* node = table_->get(key);
  reader_->mark_visited(node);
  return node;
}

void ConfigSection::error(std::string_view key, std::string message) {
  reader_->add_error(full_key(key), std::move(message), table_ != nullptr ? table_->get(key) : nullptr);
}

core::Duration ConfigSection::seconds(std::string_view key, core::Duration fallback, double min_s,
                                      double max_s) {
  return core::from_seconds(number(key, core::to_seconds(fallback), min_s, max_s));
}

double ConfigSection::number(std::string_view key, double fallback, double min, double max) {
  const toml::node* node = lookup(key);
  if (node == nullptr) {
    return fallback;
  }
  double value = 0.0;
  if (auto i = node->value_exact<std::int64_t>()) {
    value = static_cast<double>(*i);
  } else if (auto f = node->value_exact<double>()) {
    value = *f;
  } else {
    reader_->add_error(full_key(key), "expected a number, got " + type_name(*node), node);
    return fallback;
  }
  if (!std::isfinite(value) || value < min || value > max) {
    reader_->add_error(
        full_key(key),
        number_text(value) + " is out of range: allowed " + number_text(min) + " to " + number_text(max),
        node);
    return fallback;
  }
  return value;
}

std::int64_t ConfigSection::integer(std::string_view key, std::int64_t fallback, std::int64_t min,
                                    std::int64_t max) {
  const toml::node* node = lookup(key);
  if (node == nullptr) {
    return fallback;
  }
  auto i = node->value_exact<std::int64_t>();
  if (!i) {
    reader_->add_error(full_key(key), "expected an integer, got " + type_name(*node), node);
    return fallback;
  }
  if (*i < min || *i > max) {
    reader_->add_error(full_key(key),
                       std::to_string(*i) + " is out of range: allowed " + std::to_string(min) + " to " +
                           std::to_string(max),
                       node);
    return fallback;
  }
  return *i;
}

bool ConfigSection::boolean(std::string_view key, bool fallback) {
  const toml::node* node = lookup(key);
  if (node == nullptr) {
    return fallback;
  }
  auto b = node->value_exact<bool>();
  if (!b) {
    reader_->add_error(full_key(key), "expected true or false, got " + type_name(*node), node);
    return fallback;
  }
  return *b;
}

std::string ConfigSection::string(std::string_view key, std::string_view fallback) {
  const toml::node* node = lookup(key);
  if (node == nullptr) {
    return std::string(fallback);
  }
  auto s = node->value_exact<std::string>();
  if (!s) {
    reader_->add_error(full_key(key), "expected a string, got " + type_name(*node), node);
    return std::string(fallback);
  }
  // TOML allows "\u0000"; every string here is a path or a name for a C call, which would stop there.
  if (s->find('\0') != std::string::npos) {
    reader_->add_error(full_key(key), "contains a NUL character (\\u0000), which no path or name may hold",
                       node);
    return std::string(fallback);
  }
  return *s;
}

std::string ConfigSection::choice(std::string_view key, std::string_view fallback,
                                  std::initializer_list<std::string_view> allowed) {
  const bool present = has(key);
  std::string value = string(key, fallback);
  if (present && std::find(allowed.begin(), allowed.end(), value) == allowed.end()) {
    std::string list;
    for (std::string_view a : allowed) {
      list += (list.empty() ? "\"" : ", \"") + std::string(a) + "\"";
    }
    reader_->add_error(full_key(key), "\"" + value + "\" is not allowed: one of " + list, table_->get(key));
    return std::string(fallback);
  }
  return value;
}

ConfigSection ConfigSection::section(std::string_view key) {
  const toml::node* node = lookup(key);
  if (node == nullptr) {
    return ConfigSection(*reader_, nullptr, full_key(key));
  }
  if (!node->is_table()) {
    reader_->add_error(full_key(key), "expected a table, got " + type_name(*node), node);
    return ConfigSection(*reader_, nullptr, full_key(key));
  }
  return ConfigSection(*reader_, node->as_table(), full_key(key));
}

ConfigSection ConfigReader::section(std::string_view name) {
  const toml::node* node = root_.get(name);
  mark_visited(node);
  if (node == nullptr) {
    return ConfigSection(*this, nullptr, std::string(name));
  }
  if (!node->is_table()) {
    add_error(std::string(name), "expected a table, got " + type_name(*node), node);
    return ConfigSection(*this, nullptr, std::string(name));
  }
  return ConfigSection(*this, node->as_table(), std::string(name));
}

void ConfigReader::add_error(std::string key, std::string message, const toml::node* where) {
  errors_.push_back({std::move(key), std::move(message), line_of(where)});
}

void ConfigReader::mark_visited(const toml::node* node) {
  if (node != nullptr) {
    visited_.push_back(node);
  }
}

void ConfigReader::collect_unknown(const toml::table& table, const std::string& prefix) {
  for (const auto& [key, node] : table) {
    const std::string path = prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
    if (std::find(visited_.begin(), visited_.end(), &node) == visited_.end()) {
      add_error(path, "unknown key", &node);
      continue;
    }
    if (const toml::table* sub = node.as_table()) {
      collect_unknown(*sub, path);
    }
  }
}

void ConfigReader::finish() {
  collect_unknown(root_, "");
  std::stable_sort(errors_.begin(), errors_.end(),
                   [](const ConfigError& a, const ConfigError& b) { return a.line < b.line; });
}

}  // namespace robogame::config
