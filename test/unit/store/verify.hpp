#pragma once
// Checks after a crash or a fault: the file opens through the production path without being moved aside,
// and every acknowledged game is there with its result.

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>

#include "hal/store/database.hpp"

namespace robogame::store::testing {

// Opens `path` as the service would at start-up. Returns the number of stored finished games;
// records a test failure when the file had to be moved aside or an acknowledged game is missing. The paths
// of the games in `read_paths` (default: all of `acked`) are read back too (check() has verified every
// stored path's checksum and framing already). `max_id`, when given, gets the largest stored game id (any
// result).
inline std::size_t expect_acknowledged_present(const std::string& path, const std::set<GameId>& acked,
                                               const std::set<GameId>* read_paths = nullptr,
                                               GameId* max_id = nullptr) {
  DatabaseParams params;
  params.path = path;
  std::unique_ptr<Database> db;
  OpenReport report;
  const Status s = Database::open(params, db, report);
  EXPECT_TRUE(s.is_ok()) << s.message;
  EXPECT_FALSE(report.moved_aside) << report.problem;
  if (!s.is_ok() || db == nullptr) {
    return 0;
  }
  // open() has run quick_check and verified every row's checksum already.
  std::set<GameId> finished;
  const Status r = db->for_each_game(0, [&](const StoredGame& g) {
    if (max_id != nullptr) {
      *max_id = std::max(*max_id, g.id);
    }
    if (g.result != GameResult::kRunning && g.result != GameResult::kAbandoned) {
      finished.insert(g.id);
    }
  });
  EXPECT_TRUE(r.is_ok()) << r.message;
  for (GameId id : acked) {
    EXPECT_TRUE(finished.count(id) == 1) << "acknowledged game " << id << " is missing";
  }
  for (GameId id : read_paths != nullptr ? *read_paths : acked) {
    std::vector<PathSample> samples;
    EXPECT_TRUE(db->path(id, samples).is_ok());
    EXPECT_FALSE(samples.empty()) << "acknowledged game " << id << " has no path";
  }
  return finished.size();
}

}  // namespace robogame::store::testing
