// The connection: opening for writing (checks, move-aside of a damaged file, the writer lock), reopening,
// read-only opening and snapshots, errors, and the transaction guard. The schema, the writes, the case
// log, the checks with the salvage and the reads are in database_*.cpp.

#include "hal/store/database.hpp"

#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "hal/store/database_internal.hpp"
#include "hal/store/io_vfs.hpp"

namespace robogame::store {

using namespace detail;

const char* status_code_name(StatusCode code) {
  switch (code) {
    case StatusCode::kOk:
      return "ok";
    case StatusCode::kIoError:
      return "io-error";
    case StatusCode::kCorrupt:
      return "corrupt";
    case StatusCode::kUnsupported:
      return "unsupported";
    case StatusCode::kInvalid:
      return "invalid";
    case StatusCode::kBusy:
      return "busy";
    case StatusCode::kDisabled:
      return "disabled";
  }
  return "unknown";
}

const char* game_result_name(GameResult result) {
  switch (result) {
    case GameResult::kRunning:
      return "running";
    case GameResult::kPositive:
      return "positive";
    case GameResult::kNegative:
      return "negative";
    case GameResult::kAbandoned:
      return "abandoned";
  }
  return "unknown";
}

bool parse_game_result(const char* text, GameResult& out) {
  for (GameResult r :
       {GameResult::kRunning, GameResult::kPositive, GameResult::kNegative, GameResult::kAbandoned}) {
    if (text != nullptr && std::strcmp(text, game_result_name(r)) == 0) {
      out = r;
      return true;
    }
  }
  return false;
}

namespace {

std::string utc_stamp() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y%m%dT%H%M%SZ", &tm);
  return buffer;
}

bool file_exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

bool file_is_empty_or_missing(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) != 0 || st.st_size == 0;
}

const char* file_kind(mode_t mode) {
  if (S_ISDIR(mode)) {
    return "a directory";
  }
  if (S_ISFIFO(mode)) {
    return "a FIFO";
  }
  if (S_ISSOCK(mode)) {
    return "a socket";
  }
  if (S_ISBLK(mode)) {
    return "a block device";
  }
  return "a character device";
}

// Ok when `path` is a regular file (a symbolic link to one too) or does not exist; kInvalid otherwise. A
// device has no size, so it would pass for an empty file and get a new database written over it (a typo
// naming /dev/mmcblk0 would overwrite the card), with the journal and the lock file created in /dev.
Status expect_regular_file_or_none(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || S_ISREG(st.st_mode)) {
    return Status::ok();  // a missing file is created; other stat errors surface when it is opened
  }
  return Status::error(StatusCode::kInvalid, path + " is " + file_kind(st.st_mode) +
                                                 ", not a regular file: no database is read or written there "
                                                 "(check [store] path)");
}

std::string directory_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) {
    return ".";
  }
  return slash == 0 ? "/" : path.substr(0, slash);
}

// Makes the renames in a directory durable. Returns 0 or the errno.
int sync_directory(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) {
    return errno;
  }
  const int rc = ::fsync(fd) == 0 ? 0 : errno;
  ::close(fd);
  return rc;
}

// Renames PATH (and PATH-wal) to PATH.corrupt-STAMP[-n] and removes a PATH-shm. Returns ok with `moved_to`.
Status move_aside(const DatabaseParams& params, std::string& moved_to) {
  const RenameFunction do_rename = params.rename != nullptr ? params.rename : ::rename;
  const std::string base = params.path + ".corrupt-" + utc_stamp();
  moved_to = base;
  for (int n = 2; file_exists(moved_to) && n < 1000; ++n) {
    moved_to = base + "-" + std::to_string(n);
  }
  if (do_rename(params.path.c_str(), moved_to.c_str()) != 0) {
    const int e = errno;
    return Status::error(StatusCode::kIoError, "cannot move " + params.path + " aside to " + moved_to + ": " +
                                                   std::strerror(e) + " (errno " + std::to_string(e) + ")");
  }
  const std::string wal = params.path + "-wal";
  if (file_exists(wal) && do_rename(wal.c_str(), (moved_to + "-wal").c_str()) != 0) {
    // A WAL left beside a fresh file would be replayed into it: it must go, even if only by deletion.
    const int e = errno;
    spdlog::error("store: cannot rename {} aside ({}); deleting it", wal, std::strerror(e));
    if (::unlink(wal.c_str()) != 0 && errno != ENOENT) {
      return Status::error(StatusCode::kIoError, "cannot remove " + wal + ": " + std::strerror(errno));
    }
  }
  ::unlink((params.path + "-shm").c_str());  // left by an older build or by SQLite's own shell
  if (const int e = sync_directory(directory_of(params.path)); e != 0) {
    spdlog::warn("store: fsync of directory {} failed: {}", directory_of(params.path), std::strerror(e));
  }
  return Status::ok();
}

// The writer lock: an exclusive flock on PATH.lock. A lock file of its own rather than a flock on the
// database: closing any descriptor of the database file would drop the POSIX locks SQLite holds on it.
// Returns ok with `fd` set (the caller closes it to unlock), kBusy when another process holds it, or
// kIoError.
Status lock_writer(const std::string& path, int& fd) {
  const std::string lock_path = path + ".lock";
  fd = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int e = errno;
    return Status::error(StatusCode::kIoError, "cannot open lock file " + lock_path + ": " +
                                                   std::strerror(e) + " (errno " + std::to_string(e) + ")");
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    ::close(fd);
    fd = -1;
    if (e == EWOULDBLOCK) {
      return Status::error(StatusCode::kBusy,
                           path + " is open for writing in another process (" + lock_path + " is locked)");
    }
    return Status::error(StatusCode::kIoError, "cannot lock " + lock_path + ": " + std::strerror(e) +
                                                   " (errno " + std::to_string(e) + ")");
  }
  return Status::ok();
}

}  // namespace

void register_vfs() {
  IoVfs::counting();
}

Database::~Database() {
  sqlite3_close_v2(db_);
  if (lock_fd_ >= 0) {
    ::close(lock_fd_);  // after the connection: the next writer finds everything committed or rolled back
  }
}

Status Database::error(const char* what, int rc) {
  std::string message = what;
  message += ": ";
  message += db_ != nullptr ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
  message += " (SQLite code " + std::to_string(rc);
  int sys = db_ != nullptr ? sqlite3_system_errno(db_) : 0;
  if (sys == 0) {
    sys = IoVfs::last_errno();  // SQLite keeps no errno for SQLITE_FULL
  }
  if (sys != 0 &&
      ((rc & 0xFF) == SQLITE_IOERR || (rc & 0xFF) == SQLITE_FULL || (rc & 0xFF) == SQLITE_CANTOPEN)) {
    message += ", errno " + std::to_string(sys) + " " + std::strerror(sys);
  }
  message += ")";
  StatusCode code = StatusCode::kIoError;
  switch (rc & 0xFF) {
    case SQLITE_CORRUPT:
    case SQLITE_NOTADB:
      code = StatusCode::kCorrupt;
      break;
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
      code = StatusCode::kBusy;
      break;
    default:
      break;
  }
  return Status::error(code, std::move(message));
}

std::function<Status(const char*, int)> Database::fail_with_sqlite_error() {
  return [this](const char* what, int rc) { return error(what, rc); };
}

Status Database::exec(const char* sql, const char* what) {
  const int rc = sqlite3_exec(db_, sql, nullptr, nullptr, nullptr);
  return rc == SQLITE_OK ? Status::ok() : error(what, rc);
}

Database::Transaction::Transaction(Database& db, const char* what) : db_(db) {
  IoVfs::clear_last_errno();
  begun_ = db_.exec("BEGIN IMMEDIATE", what);
  open_ = begun_.is_ok();
}

Database::Transaction::~Transaction() {
  if (open_) {
    db_.rollback();
  }
}

Status Database::Transaction::commit(const char* what) {
  open_ = false;  // a failed COMMIT is rolled back by Database::commit
  return db_.commit(what);
}

Status Database::commit(const char* what) {
  const int rc = sqlite3_exec(db_, "COMMIT", nullptr, nullptr, nullptr);
  if (rc != SQLITE_OK) {
    Status s = error(what, rc);
    rollback();
    return s;
  }
  return Status::ok();
}

void Database::rollback() {
  if (sqlite3_get_autocommit(db_) == 0) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }
}

Status Database::configure(const DatabaseParams& params) {
  if (Status s = configure_for_checks(params); !s.is_ok()) {
    return s;
  }
  return configure_for_writes(params);
}

Status Database::configure_for_checks(const DatabaseParams& params) {
  case_log_fold_rows_ = std::max(params.case_log_fold_rows, 1);
  sqlite3_extended_result_codes(db_, 1);
  sqlite3_busy_timeout(db_, params.busy_timeout_ms);
  // A failed check closes the connection: a checkpoint then would write the WAL's pages into the file.
  sqlite3_db_config(db_, SQLITE_DBCONFIG_NO_CKPT_ON_CLOSE, 1, nullptr);
  // Must precede the first access in WAL mode: the WAL index then lives in this connection's heap (the VFS
  // has no shared memory), and the connection holds the file's lock until it closes.
  if (Status s = exec("PRAGMA locking_mode=EXCLUSIVE", "set exclusive locking"); !s.is_ok()) {
    return s;
  }
  if (Status s = exec("PRAGMA cell_size_check=ON", "enable cell size checks"); !s.is_ok()) {
    return s;
  }
  return exec("PRAGMA query_only=ON", "set query_only");
}

Status Database::configure_for_writes(const DatabaseParams& params) {
  if (Status s = exec("PRAGMA query_only=OFF", "clear query_only"); !s.is_ok()) {
    return s;
  }
  sqlite3_db_config(db_, SQLITE_DBCONFIG_NO_CKPT_ON_CLOSE, 0, nullptr);
  // page_size only takes effect before the first table is created, i.e. on a new file.
  const std::string page_size = "PRAGMA page_size=" + std::to_string(params.page_size);
  if (Status s = exec(page_size.c_str(), "set page size"); !s.is_ok()) {
    return s;
  }
  {
    Statement st(db_, "PRAGMA journal_mode=WAL");
    if (st.prepare_rc() != SQLITE_OK) {
      return error("set WAL mode", st.prepare_rc());
    }
    const int rc = st.step();
    if (rc != SQLITE_ROW) {
      return error("set WAL mode", rc);
    }
    if (std::string_view(st.text(0) != nullptr ? st.text(0) : "") != "wal") {
      return Status::error(StatusCode::kIoError, "set WAL mode: SQLite kept journal mode '" +
                                                     std::string(st.text(0) ? st.text(0) : "") + "'");
    }
  }
  const std::string checkpoint =
      "PRAGMA wal_autocheckpoint=" + std::to_string(params.wal_autocheckpoint_pages);
  if (Status s = exec(checkpoint.c_str(), "set checkpoint interval"); !s.is_ok()) {
    return s;
  }
  return exec("PRAGMA synchronous=FULL", "set synchronous=FULL");
}

namespace {

// Opens and configures one file; used by open() twice (the file, then a fresh one after moving it aside).
Status open_handle(const DatabaseParams& params, sqlite3*& db) {
  const char* vfs = params.vfs.empty() ? nullptr : params.vfs.c_str();
  const int rc = sqlite3_open_v2(params.path.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, vfs);
  if (rc != SQLITE_OK) {
    std::string message =
        "open " + params.path + ": " + (db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(rc));
    sqlite3_close_v2(db);
    db = nullptr;
    return Status::error(StatusCode::kIoError, message);
  }
  return Status::ok();
}

// SQLite opens a file it may not write read-only without a word, and every commit then fails with "attempt
// to write a readonly database". Returns the refusal, naming who we are and whose the file is.
Status read_only_error(const std::string& path) {
  struct stat st {};
  std::string owner = "unknown owner";
  if (::stat(path.c_str(), &st) == 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
    owner = "owner uid " + std::to_string(st.st_uid) + " gid " + std::to_string(st.st_gid) + ", mode " + mode;
  }
  return Status::error(StatusCode::kIoError,
                       path + " is read-only for this process (uid " + std::to_string(::geteuid()) +
                           ", gid " + std::to_string(::getegid()) + "; the file: " + owner +
                           "): no game could be stored; give the file to the service's user or make it "
                           "writable");
}

}  // namespace

Status Database::open(const DatabaseParams& params, std::unique_ptr<Database>& out, OpenReport& report) {
  out.reset();
  report = OpenReport{};
  register_vfs();
  if (!params.vfs.empty() && sqlite3_vfs_find(params.vfs.c_str()) == nullptr) {
    return Status::error(StatusCode::kInvalid, "unknown SQLite VFS '" + params.vfs + "'");
  }
  if (Status s = expect_regular_file_or_none(params.path); !s.is_ok()) {
    spdlog::error("store: cannot use {}: {}", params.path, s.message);
    return s;
  }
  int lock_fd = -1;
  if (Status s = lock_writer(params.path, lock_fd); !s.is_ok()) {
    spdlog::error("store: cannot use {}: {}", params.path, s.message);
    return s;
  }
  // Hands the writer lock to the Database that open() returns, or releases it on failure.
  const auto finish = [&](std::unique_ptr<Database> db, Status status) {
    if (status.is_ok() && db != nullptr) {
      db->lock_fd_ = lock_fd;
      out = std::move(db);
    } else {
      db.reset();
      ::close(lock_fd);
    }
    return status;
  };
  const auto attempt = [&](std::unique_ptr<Database>& db) -> Status {
    report.created = file_is_empty_or_missing(params.path);
    sqlite3* handle = nullptr;
    if (Status s = open_handle(params, handle); !s.is_ok()) {
      return s;
    }
    db.reset(new Database(handle));
    if (sqlite3_db_readonly(handle, "main") == 1) {
      return read_only_error(params.path);
    }
    // Everything is read and checked before the first write: a damaged file is moved aside as it was,
    // and a refused one (a newer schema) is left so.
    if (Status s = db->configure_for_checks(params); !s.is_ok()) {
      return s;
    }
    std::int64_t version = 0;
    if (Status s = db->read_schema_version(version); !s.is_ok()) {
      return s;
    }
    report.schema_version_found = static_cast<int>(version);
    if (Status s = db->check_as_of(version); !s.is_ok()) {
      return s;
    }
    if (Status s = db->configure_for_writes(params); !s.is_ok()) {
      return s;
    }
    if (Status s = db->migrate(version); !s.is_ok()) {
      return s;
    }
    std::vector<GameId> running;
    if (Status s = db->running_games(running); !s.is_ok()) {
      return s;
    }
    Status marked = db->mark_games_abandoned(running, report.games_marked_abandoned);
    if (!marked.is_ok() && marked.code != StatusCode::kCorrupt) {
      // The file is sound and was read; only this write failed (a full disk, EIO): the games stay running
      // in the file, and the store marks them with its first commit that gets through.
      spdlog::error(
          "store: {}: {}; the file is kept, and {} interrupted game(s) will be marked abandoned "
          "with the next commit that succeeds",
          params.path, marked.message, running.size());
      report.games_to_mark_abandoned = std::move(running);
      return Status::ok();
    }
    return marked;
  };

  if (file_exists(params.path) && file_is_empty_or_missing(params.path)) {
    report.was_empty_file = true;
    spdlog::warn(
        "store: {} exists but is empty (0 bytes): starting a new database in it; whatever it held "
        "was gone before this start",
        params.path);
  }
  std::unique_ptr<Database> db;
  Status first = attempt(db);
  if (first.is_ok()) {
    return finish(std::move(db), first);
  }
  db.reset();
  if (first.code != StatusCode::kCorrupt) {
    // Only damage inside the file is a reason to move it aside. A full disk, an I/O error, a read-only file
    // or missing permissions say nothing about its content: it stays where it is, untouched, for the next
    // start (or a person) to use once the cause is gone.
    if (first.code == StatusCode::kUnsupported || first.code == StatusCode::kBusy ||
        first.code == StatusCode::kInvalid) {
      spdlog::error("store: cannot use {}: {}", params.path, first.message);
    } else {
      spdlog::error(
          "store: cannot use {}: {}; the file is left in place and persistence is disabled "
          "until the next start",
          params.path, first.message);
    }
    return finish(nullptr, first);
  }
  // One error line for the whole move-aside (the operator's one place to look), written once its outcome
  // is known.
  report.problem = first.message;
  std::string moved_to;
  if (Status s = move_aside(params, moved_to); !s.is_ok()) {
    spdlog::error("store: {} is unusable ({}) and cannot be moved aside ({}); persistence is disabled",
                  params.path, first.message, s.message);
    return finish(nullptr, Status::error(s.code, first.message + "; " + s.message));
  }
  report.moved_aside = true;
  report.moved_to = moved_to;
  OpenReport fresh_report;
  Status fresh = attempt(db);
  if (!fresh.is_ok()) {
    spdlog::error(
        "store: {} was unusable ({}) and moved aside to {}; the fresh file failed too ({}); "
        "persistence is disabled",
        params.path, first.message, moved_to, fresh.message);
    return finish(nullptr, fresh);
  }
  // Keep what can be verified: rows of the old file whose checksums still match.
  std::string salvage = "nothing could be read from it";
  const std::string scratch = moved_to + ".salvage";
  if (sqlite3* handle = open_salvage_copy(moved_to, scratch); handle != nullptr) {
    std::unique_ptr<Database> old(new Database(handle));
    std::uint64_t rows = 0;
    if (Status s = db->copy_verified_rows_from(*old, rows); s.is_ok()) {
      report.rows_salvaged = rows;
      salvage = std::to_string(rows) + " verified rows copied into the fresh file";
    } else {
      salvage = "nothing salvaged: " + s.message;
    }
  }
  remove_salvage_copy(scratch);
  spdlog::error("store: {} was unusable ({}); moved it aside to {} and started a fresh file; {}", params.path,
                first.message, moved_to, salvage);
  report.created = true;
  return finish(std::move(db), Status::ok());
}

Status Database::reopen(const DatabaseParams& params, std::unique_ptr<Database>& out) {
  int lock_fd = -1;
  if (out != nullptr) {
    std::swap(lock_fd, out->lock_fd_);
  }
  out.reset();
  if (lock_fd < 0) {
    if (Status s = lock_writer(params.path, lock_fd); !s.is_ok()) {
      return s;
    }
  }
  sqlite3* handle = nullptr;
  Status s = open_handle(params, handle);
  std::unique_ptr<Database> db(handle != nullptr ? new Database(handle) : nullptr);
  if (s.is_ok()) {
    s = db->configure(params);
  }
  if (!s.is_ok()) {
    db.reset();
    ::close(lock_fd);
    return s;
  }
  db->lock_fd_ = lock_fd;
  out = std::move(db);
  return Status::ok();
}

Status Database::open_read_only(const std::string& path, std::unique_ptr<Database>& out) {
  out.reset();
  if (!file_exists(path)) {
    return Status::error(StatusCode::kIoError, "cannot open " + path + ": no such file");
  }
  if (Status s = expect_regular_file_or_none(path); !s.is_ok()) {
    return s;
  }
  // A shared flock on PATH.lock: refused while a writer (the service) holds it exclusively, and it keeps a
  // writer from starting on the file while this reader has it. No lock file: no writer ever had the file.
  const std::string lock_path = path + ".lock";
  int lock_fd = ::open(lock_path.c_str(), O_RDONLY | O_CLOEXEC);
  if (lock_fd >= 0 && ::flock(lock_fd, LOCK_SH | LOCK_NB) != 0) {
    const int e = errno;
    ::close(lock_fd);
    if (e == EWOULDBLOCK) {
      return Status::error(StatusCode::kBusy,
                           path + " is in use by a running service (it holds " + lock_path + ")");
    }
    return Status::error(StatusCode::kIoError, "cannot lock " + lock_path + ": " + std::strerror(e) +
                                                   " (errno " + std::to_string(e) + ")");
  }
  register_vfs();
  sqlite3* handle = nullptr;
  // Read-write without CREATE, only for the file's lock: WAL in EXCLUSIVE locking mode takes the database's
  // write lock even to read. Nothing is written (query_only), nor checkpointed when the connection closes.
  const int rc = sqlite3_open_v2(path.c_str(), &handle, SQLITE_OPEN_READWRITE, IoVfs::counting().name());
  std::unique_ptr<Database> db(new Database(handle));
  db->lock_fd_ = lock_fd;
  if (rc != SQLITE_OK) {
    return db->error(("open " + path).c_str(), rc);
  }
  if (sqlite3_db_readonly(handle, "main") == 1) {
    return Status::error(
        StatusCode::kIoError,
        "cannot read " + path + ": this user (uid " + std::to_string(::geteuid()) +
            ") may not write it, and reading it takes its write lock; run as the file's owner");
  }
  sqlite3_extended_result_codes(handle, 1);
  sqlite3_db_config(handle, SQLITE_DBCONFIG_NO_CKPT_ON_CLOSE, 1, nullptr);
  if (Status s = db->exec("PRAGMA locking_mode=EXCLUSIVE", "set exclusive locking"); !s.is_ok()) {
    return s;
  }
  if (Status s = db->exec("PRAGMA query_only=ON", "set query_only"); !s.is_ok()) {
    return s;
  }
  if (Status s = db->expect_schema_version(path); !s.is_ok()) {
    return s;
  }
  out = std::move(db);
  return Status::ok();
}

Status Database::expect_schema_version(const std::string& path) {
  Statement st(db_, "PRAGMA user_version");
  const int step = st.prepare_rc() == SQLITE_OK ? st.step() : st.prepare_rc();
  if (step != SQLITE_ROW) {
    return error(("read schema version of " + path).c_str(), step);
  }
  const std::int64_t version = st.i64(0);
  if (version != kSchemaVersion) {
    return Status::error(version > kSchemaVersion ? StatusCode::kUnsupported : StatusCode::kCorrupt,
                         path + " has schema version " + std::to_string(version) + ", this build reads " +
                             std::to_string(kSchemaVersion));
  }
  return Status::ok();
}

Status Database::open_copy(const std::string& path, std::unique_ptr<Database>& out) {
  out.reset();
  if (!file_exists(path)) {
    return Status::error(StatusCode::kIoError, "cannot open " + path + ": no such file");
  }
  if (Status s = expect_regular_file_or_none(path); !s.is_ok()) {
    return s;
  }
  register_vfs();
  // immutable: SQLite takes no lock and looks for no WAL; true of a copy, which nobody writes.
  std::string uri = "file:";
  for (const char c : path) {
    if (c == '?' || c == '#' || c == '%') {
      char escaped[4];
      std::snprintf(escaped, sizeof escaped, "%%%02X", static_cast<unsigned char>(c));
      uri += escaped;
    } else {
      uri += c;
    }
  }
  uri += "?immutable=1";
  sqlite3* handle = nullptr;
  const int rc =
      sqlite3_open_v2(uri.c_str(), &handle, SQLITE_OPEN_READONLY | SQLITE_OPEN_URI, IoVfs::counting().name());
  std::unique_ptr<Database> db(new Database(handle));
  if (rc != SQLITE_OK) {
    return db->error(("open " + path).c_str(), rc);
  }
  sqlite3_extended_result_codes(handle, 1);
  if (Status s = db->expect_schema_version(path); !s.is_ok()) {
    return s;
  }
  out = std::move(db);
  return Status::ok();
}

Status Database::write_copy(const std::string& dest) {
  const std::string partial = dest + ".partial";
  for (const std::string& p : {dest, partial}) {
    if (file_exists(p)) {
      return Status::error(StatusCode::kInvalid, "cannot write a copy to " + p + ": the file exists");
    }
  }
  sqlite3* out = nullptr;
  int rc = sqlite3_open_v2(partial.c_str(), &out, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr);
  std::string failure;
  if (rc == SQLITE_OK) {
    // No -shm beside the copy while it is written.
    rc = sqlite3_exec(out, "PRAGMA locking_mode=EXCLUSIVE", nullptr, nullptr, nullptr);
    failure = rc != SQLITE_OK ? sqlite3_errmsg(out) : "";
  }
  if (rc == SQLITE_OK) {
    sqlite3_backup* backup = sqlite3_backup_init(out, "main", db_, "main");
    if (backup == nullptr) {
      rc = sqlite3_errcode(out);
      failure = sqlite3_errmsg(out);
    } else {
      rc = sqlite3_backup_step(backup, -1);  // all pages in one step: one consistent read of the source
      sqlite3_backup_finish(backup);
      if (rc == SQLITE_DONE) {
        rc = SQLITE_OK;
      } else {
        failure = sqlite3_errstr(rc);
      }
    }
  } else if (failure.empty()) {
    failure = out != nullptr ? sqlite3_errmsg(out) : sqlite3_errstr(rc);
  }
  if (rc == SQLITE_OK) {
    // The backup copied the WAL flag of the header: a rollback-journal file instead is readable without a
    // lock or an index (open_copy), and by any SQLite program.
    rc = sqlite3_exec(out, "PRAGMA journal_mode=DELETE", nullptr, nullptr, nullptr);
    if (rc != SQLITE_OK) {
      failure = sqlite3_errmsg(out);
    }
  }
  if (rc == SQLITE_OK && sqlite3_close(out) != SQLITE_OK) {
    rc = SQLITE_IOERR;
    failure = "closing the copy failed";
  } else if (rc != SQLITE_OK) {
    sqlite3_close_v2(out);
  }
  if (rc == SQLITE_OK && ::rename(partial.c_str(), dest.c_str()) != 0) {
    rc = SQLITE_IOERR;
    failure = std::string("rename to ") + dest + ": " + std::strerror(errno);
  }
  if (rc != SQLITE_OK) {
    ::unlink(partial.c_str());
    ::unlink((partial + "-journal").c_str());
    ::unlink((partial + "-wal").c_str());
    return Status::error(StatusCode::kIoError, "cannot write a copy to " + dest + ": " + failure +
                                                   " (SQLite code " + std::to_string(rc) + ")");
  }
  return Status::ok();
}

Status Database::begin_snapshot() {
  if (sqlite3_get_autocommit(db_) == 0) {
    return Status::ok();  // already inside one
  }
  if (Status s = exec("BEGIN", "begin read snapshot"); !s.is_ok()) {
    return s;
  }
  // BEGIN is deferred: the snapshot is taken by the first read.
  Statement st(db_, "SELECT count(*) FROM sqlite_schema");
  const int rc = st.prepare_rc() == SQLITE_OK ? st.step() : st.prepare_rc();
  if (rc != SQLITE_ROW) {
    Status s = error("take read snapshot", rc);
    rollback();
    return s;
  }
  return Status::ok();
}

void Database::end_snapshot() {
  rollback();
}

}  // namespace robogame::store
