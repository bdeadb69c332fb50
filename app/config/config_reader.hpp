#pragma once
// Typed, range-checked reading of a TOML document that collects every problem instead of stopping at the
// first. A section loader asks for each key it knows with its default and allowed range; afterwards
// ConfigReader::finish() reports every key that nobody asked for as unknown.

#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "firmware/core/time.hpp"

namespace robogame::config {

struct ConfigError {
  std::string key;         // full dotted path, e.g. "loop.rate_hz"
  std::string message;     // what is wrong and what is allowed
  std::uint32_t line = 0;  // 1-based line in the file, 0 when unknown (missing table, parse error)
};

// Formats "FILE:LINE: key: message" (LINE omitted when unknown).
std::string format_error(std::string_view file, const ConfigError& error);

// Parses TOML text into `root`. Returns false and appends one "<syntax>" error (with its line) when the
// text is not TOML; never throws.
bool parse_document(std::string_view toml_text, std::string_view source_name, toml::table& root,
                    std::vector<ConfigError>& errors);
// Reads a whole file into `text`: a regular file of at most 1 MiB (files::read_regular_file). Returns false
// and appends one "<file>" error saying why `what` cannot be read (missing, a directory, a FIFO, too large).
bool read_document(const std::string& path, std::string_view what, std::string& text,
                   std::vector<ConfigError>& errors);

class ConfigReader;

// One table of the document, e.g. [loop]. A missing table reads as empty: every key takes its default.
class ConfigSection {
 public:
  // Each getter returns the value of `key` when present, valid and in range; otherwise it records an error
  // (type or range) and returns `fallback`. A missing key returns `fallback` without an error.
  double number(std::string_view key, double fallback, double min, double max);
  std::int64_t integer(std::string_view key, std::int64_t fallback, std::int64_t min, std::int64_t max);
  // A duration written in seconds (the key's name says so, e.g. "reply_timeout_s"), range in seconds.
  core::Duration seconds(std::string_view key, core::Duration fallback, double min_s, double max_s);
  bool boolean(std::string_view key, bool fallback);
  std::string string(std::string_view key, std::string_view fallback);
  // A string that must be one of `allowed`.
  std::string choice(std::string_view key, std::string_view fallback,
                     std::initializer_list<std::string_view> allowed);
  // A nested table, e.g. section("game").section("psi0").
  ConfigSection section(std::string_view key);

  bool has(std::string_view key) const;
  // Records a cross-key problem (e.g. min above max) against `key` of this section.
  void error(std::string_view key, std::string message);
  const std::string& path() const { return path_; }

 private:
  friend class ConfigReader;
  ConfigSection(ConfigReader& reader, const toml::table* table, std::string path);
  const toml::node* lookup(std::string_view key);
  std::string full_key(std::string_view key) const;

  ConfigReader* reader_;
  const toml::table* table_;
  std::string path_;
};

class ConfigReader {
 public:
  explicit ConfigReader(const toml::table& root) : root_(root) {}

  ConfigSection section(std::string_view name);
  // Adds an "unknown key" error for every key of the document that no getter visited. Call once, last.
  void finish();

  const std::vector<ConfigError>& errors() const { return errors_; }
  void add_error(std::string key, std::string message, const toml::node* where);
  void mark_visited(const toml::node* node);

 private:
  void collect_unknown(const toml::table& table, const std::string& prefix);

  const toml::table& root_;
  std::vector<const toml::node*> visited_;
  std::vector<ConfigError> errors_;
};

}  // namespace robogame::config
