// The [store] section of the configuration file.

#include <gtest/gtest.h>

#include "app/config/config.hpp"
#include "test/support/config_errors.hpp"

namespace robogame::config {
namespace {

using test::has_error;

TEST(StoreSection, DefaultsWhenAbsent) {
  const LoadResult r = load_config_text("", "test");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.config.store.database.path, "/var/lib/robogame/robogame.db");
  EXPECT_EQ(r.config.store.database.page_size, 512);
  EXPECT_EQ(r.config.store.commit_attempts, 3);
}

TEST(StoreSection, ReadsEveryKey) {
  const LoadResult r = load_config_text(
      "[store]\npath = \"/tmp/x.db\"\npage_size = 1024\nbusy_timeout_ms = 10\nwal_autocheckpoint_pages = 50\n"
      "case_log_fold_rows = 9\n"
      "commit_attempts = 5\nretry_backoff_ms = 7\nmax_path_samples_per_game = "
      "100\n"
      "max_cases_per_evaluation = 64\n",
      "test");
  ASSERT_TRUE(r.ok()) << r.errors.front().key << ": " << r.errors.front().message;
  const store::StoreParams& p = r.config.store;
  EXPECT_EQ(p.database.path, "/tmp/x.db");
  EXPECT_EQ(p.database.page_size, 1024);
  EXPECT_EQ(p.database.busy_timeout_ms, 10);
  EXPECT_EQ(p.database.wal_autocheckpoint_pages, 50);
  EXPECT_EQ(p.database.case_log_fold_rows, 9);
  EXPECT_EQ(p.commit_attempts, 5);
  EXPECT_EQ(p.retry_backoff.count(), 7);
  EXPECT_EQ(p.max_path_samples_per_game, 100U);
  EXPECT_EQ(p.max_cases_per_evaluation, 64U);
}

TEST(StoreSection, RejectsBadValuesByName) {
  const LoadResult r = load_config_text(
      "[store]\npath = \"\"\npage_size = 1000\ncommit_attempts = 0\nmax_cases_per_evaluation = 99999\n"
      "surprise = 1\n",
      "test");
  EXPECT_TRUE(has_error(r, "store.path"));
  EXPECT_TRUE(has_error(r, "store.page_size"));
  EXPECT_TRUE(has_error(r, "store.commit_attempts"));
  EXPECT_TRUE(has_error(r, "store.max_cases_per_evaluation"));
  EXPECT_TRUE(has_error(r, "store.surprise"));
}

}  // namespace
}  // namespace robogame::config
