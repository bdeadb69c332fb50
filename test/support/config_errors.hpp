// Checks on a configuration load result shared by the configuration tests of every section.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <string_view>

#include "app/config/config.hpp"

namespace robogame::test {

// Returns true when the load reported an error on exactly `key` whose message contains `fragment`
// (an empty fragment matches any message on that key). `Result` is any load result with a list of
// config::ConfigError named `errors` (the service's LoadResult, the rig's RigConfigResult).
template <typename Result>
bool has_error(const Result& result, std::string_view key, std::string_view fragment = {}) {
  return std::any_of(result.errors.begin(), result.errors.end(), [&](const config::ConfigError& e) {
    return e.key == key && e.message.find(fragment) != std::string::npos;
  });
}

// Adds one test failure per error of the load, each formatted as the service would print it.
inline void expect_no_errors(const config::LoadResult& result, std::string_view source_name) {
  for (const auto& e : result.errors) {
    ADD_FAILURE() << config::format_error(source_name, e);
  }
}

}  // namespace robogame::test
