#include "app/config/config.hpp"

namespace robogame::config {

void load_store_section(ConfigReader& reader, store::StoreParams& out) {
  ConfigSection s = reader.section("store");
  out.database.path = s.string("path", out.database.path);
  if (out.database.path.empty()) {
    s.error("path", "must name the database file");
  }
  // SQLite accepts powers of two from 512 to 65536; it applies to new files only.
  const std::int64_t page_size = s.integer("page_size", out.database.page_size, 512, 65536);
  if ((page_size & (page_size - 1)) != 0) {
    s.error("page_size", "must be a power of two from 512 to 65536");
  } else {
    out.database.page_size = static_cast<int>(page_size);
  }
  out.database.busy_timeout_ms =
      static_cast<int>(s.integer("busy_timeout_ms", out.database.busy_timeout_ms, 0, 60000));
  out.database.wal_autocheckpoint_pages = static_cast<int>(
      s.integer("wal_autocheckpoint_pages", out.database.wal_autocheckpoint_pages, 10, 100000));
  out.database.case_log_fold_rows =
      static_cast<int>(s.integer("case_log_fold_rows", out.database.case_log_fold_rows, 1, 100000));
  out.commit_attempts = static_cast<int>(s.integer("commit_attempts", out.commit_attempts, 1, 20));
  out.retry_backoff =
      std::chrono::milliseconds(s.integer("retry_backoff_ms", out.retry_backoff.count(), 0, 10000));
  out.max_path_samples_per_game = static_cast<std::size_t>(s.integer(
      "max_path_samples_per_game", static_cast<std::int64_t>(out.max_path_samples_per_game), 0, 1000000));
  out.max_cases_per_evaluation = static_cast<std::size_t>(
      s.integer("max_cases_per_evaluation", static_cast<std::int64_t>(out.max_cases_per_evaluation), 1,
                static_cast<std::int64_t>(store::Store::kQueueCapacity * store::Store::kCasesPerMessage)));
}

}  // namespace robogame::config
