#pragma once
// The synchronous SQLite layer of the store: opening with integrity checks, the schema and its migrations,
// one transaction per game event, and the reads that start-up and robogame-tool need. Not thread-safe: one
// thread owns a Database at a time (start-up, then the writer thread).
//
// Every fallible call returns a Status whose message names the operation, SQLite's text and code and, for
// file-system errors, the errno; nothing throws.

#include <sqlite3.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "firmware/cbr/case.hpp"
#include "hal/store/records.hpp"
#include "hal/store/status.hpp"

namespace robogame::store {

// The schema version this build writes (PRAGMA user_version).
constexpr int kSchemaVersion = 2;

// rename(2)-compatible hook: tests inject rename faults through it. Returns 0 or -1 with errno set.
using RenameFunction = int (*)(const char* from, const char* to);

// Registers the counting VFS (io_vfs.hpp) with SQLite, once; open() and open_read_only() call
// it. Returns nothing; never fails.
void register_vfs();

struct DatabaseParams {
  std::string path = "/var/lib/robogame/robogame.db";  // in the unit's StateDirectory; -wal beside it
  // SQLite VFS name (io_vfs.hpp): "robogame-count", or in tests "robogame-fault" (test/support/fault_vfs.hpp,
  // which wraps it). "" = SQLite's own. The file is always opened in EXCLUSIVE locking mode, so the WAL index
  // is in the connection's heap whichever it is.
  std::string vfs = "robogame-count";
  int page_size = 512;         // bytes, for new files only; see docs/storage.md for the choice
  int busy_timeout_ms = 2000;  // wait for another process's lock on the database file
  // Checkpoint when the WAL passes this many pages (SQLite's default is 1000). 4000 pages (2 MB of WAL,
  // about 40 games) write the database's changed pages less often: docs/storage.md, "Measured".
  int wal_autocheckpoint_pages = 4000;
  // Case changes are appended to the case log, one row per period, and folded into the cases table once
  // the log holds this many rows (in the transaction that reaches it): a period's updates then cost the
  // log's last page or two instead of one page per updated case. See docs/storage.md, "The case log".
  int case_log_fold_rows = 64;
  RenameFunction rename = nullptr;  // nullptr = ::rename
};

// What start-up found and did, for the log and the health report.
struct OpenReport {
  bool created = false;             // the file did not exist or was empty
  bool moved_aside = false;         // a corrupt or unreadable file was renamed out of the way
  std::string moved_to;             // its new name
  std::string problem;              // why it was moved aside
  std::uint64_t rows_salvaged = 0;  // rows copied back from the moved-aside file (checksums verified)
  int schema_version_found = 0;     // user_version before migrations
  std::uint64_t games_marked_abandoned = 0;  // games left "running" by a crash
  // Games left "running" that could not be marked abandoned at open (the write failed: a full disk, EIO);
  // the store marks them with its next commit that succeeds.
  std::vector<GameId> games_to_mark_abandoned;
  bool was_empty_file = false;  // PATH existed with 0 bytes (warned: taken as a new file)
};

class Database {
 public:
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  // Opens `params.path` for writing: checks integrity (quick_check plus every row's checksum), migrates the
  // schema, and turns games left running into abandoned ones (when that write fails for want of space or
  // an I/O error, the ids are left in report.games_to_mark_abandoned and open succeeds). A corrupt file
  // (SQLite's CORRUPT or NOTADB, a failed quick_check or row checksum, a broken schema) is renamed to
  // PATH.corrupt-YYYYmmddTHHMMSSZ (with its -wal), logged at error level, its verifiable rows are copied into
  // a fresh file, and that fresh file is opened. Any other failure (ENOSPC, EIO, EROFS, EACCES, a read-only
  // file) leaves the file in place and returns the error. Returns ok with `out` set; kUnsupported when the
  // file has a newer schema (left untouched); kInvalid when `params.path` exists and is not a regular file
  // (a device, a FIFO, a directory: nothing is created beside it); kBusy when another process has the file
  // open for writing (it holds PATH.lock, see below); kIoError for a file that cannot be opened, read or
  // written, or when moving aside or creating the fresh file fails (then `out` is null). Never throws.
  //
  // One writer: a writing Database holds an exclusive flock(2) on PATH.lock (created beside the file, never
  // written) for its lifetime, so a second service or simulator on the same file is refused instead of
  // interleaving game ids with the first. Readers (open_read_only) take it shared. The connection itself
  // uses SQLite's EXCLUSIVE locking mode: the WAL index is in its heap, and no other connection can open
  // the file while it is open (a live file is read through a copy: write_copy()).
  static Status open(const DatabaseParams& params, std::unique_ptr<Database>& out, OpenReport& report);

  // Reopens a file that open() already accepted, without checks or repairs (after an I/O error at run time).
  // The writer lock of the Database in `out` (if any) is handed over, so no other process can slip in
  // between; `out`'s old connection is closed first. Returns ok with `out` set, or the error (`out` null).
  static Status reopen(const DatabaseParams& params, std::unique_ptr<Database>& out);

  // Opens for inspection (robogame-tool, tests): no check, no repair, no write, no checkpoint. Only when no
  // writer has the file: it takes PATH.lock shared (so no writer can start meanwhile) and the file's lock in
  // EXCLUSIVE mode, which needs write permission on the file. Returns ok with `out` set, or the error
  // (missing file, not a database, newer schema, no write permission; kBusy while a service holds the file).
  static Status open_read_only(const std::string& path, std::unique_ptr<Database>& out);

  // Opens a copy that write_copy() wrote (a file no process writes) read-only, without any lock, so that
  // a user who may only read it can. Returns ok with `out` set, or the error as open_read_only().
  static Status open_copy(const std::string& path, std::unique_ptr<Database>& out);

  // Starts a read transaction: every read until end_snapshot() (or destruction) sees the file as it was at
  // this moment, every transaction committed before it and none after, while a writer goes on committing.
  // Returns ok, or the error.
  Status begin_snapshot();
  // Ends the read transaction of begin_snapshot() (nothing when none is open). Never fails.
  void end_snapshot();

  // Writes a consistent copy of the whole file (every committed transaction, as of now) to `dest`, with
  // sqlite3_backup: first to DEST.partial, then renamed, so `dest` appears complete or not at all. On this
  // connection (the writer's thread); a live file can be read through the copy. Returns ok, kInvalid when
  // `dest` or DEST.partial exists, or the error (the partial file removed).
  Status write_copy(const std::string& dest);

  // Checks the file: quick_check, schema version and tables, every row's checksum and every path blob's
  // framing. Returns ok, or kCorrupt/kIoError with the first problem found.
  Status check();

  // ---- writes: each is one transaction (BEGIN IMMEDIATE ... COMMIT); on failure it is rolled back ----
  // Inserts or replaces a player. Returns ok or the error.
  Status upsert_player(const PlayerRecord& player);
  // Stores one evaluation period of `game` (0: cases only): the case updates, the deletion of the cases the
  // base evicted (`removed`, by id; unknown ids are ignored) and the PSI sample, so that the file holds the
  // case base as it stands after the period. When `started` is given, the game's row is inserted in state
  // running in the same transaction (the start of a game costs no commit of its own). Returns ok, kInvalid
  // for a started game with id 0, or the error.
  Status commit_evaluation(GameId game, const PsiSample& psi, std::span<const CaseUpdate> cases,
                           const StoredGame* started = nullptr, std::span<const cbr::CaseId> removed = {});
  // Stores the finished game (inserting it if its start was lost) and its path; with `last_psi`, also the
  // game's last evaluation period (its PSI sample, `last_cases` and `removed` as in commit_evaluation), which
  // ends in the same tick: one commit instead of two. Returns ok, kInvalid for a running result or id 0, or
  // the error.
  Status commit_game_end(const StoredGame& game, std::span<const PathSample> path,
                         const PsiSample* last_psi = nullptr, std::span<const CaseUpdate> last_cases = {},
                         std::span<const cbr::CaseId> removed = {});

  // ---- reads ----
  // Largest game id in the file (0 when none). Returns ok or the error.
  Status max_game_id(GameId& out);
  // Copies the cases of `player` (0 = all players) into `out`, ordered by (player, id). `count` is what was
  // copied, `total` what the file holds: total > count means the arena was too small. Returns ok or the
  // error.
  Status load_cases(cbr::PlayerId player, std::span<cbr::Case> out, std::size_t& count, std::size_t& total);
  // Calls `visit` for every case (with its wall time), ordered by (player, id). Returns ok or the error.
  Status for_each_case(const std::function<void(const CaseUpdate&)>& visit);
  // Calls `visit` for every game of `player` (0 = all), ordered by id. Returns ok or the error.
  Status for_each_game(cbr::PlayerId player, const std::function<void(const StoredGame&)>& visit);
  // Calls `visit` for every game of exactly `player` (0 included: the unknown player's games), ordered by
  // id. Returns ok or the error.
  Status for_each_game_of_player(cbr::PlayerId player, const std::function<void(const StoredGame&)>& visit);
  // All players, ordered by id. Returns ok or the error.
  Status players(std::vector<PlayerRecord>& out);
  // The PSI samples of one game, ordered by period. Returns ok or the error.
  Status psi_history(GameId game, std::vector<PsiSample>& out);
  // The path of one game (empty when none was stored). Returns ok, kCorrupt for a malformed blob, or the
  // error.
  Status path(GameId game, std::vector<PathSample>& out);
  // The ids of the games in state running. Returns ok or the error.
  Status running_games(std::vector<GameId>& ids);
  // One transaction: those of `ids` still running become abandoned (`n` of them). Returns ok or the error.
  Status mark_games_abandoned(std::span<const GameId> ids, std::uint64_t& n);
  // Whether a game with this id is stored. Returns ok or the error.
  Status has_game(GameId game, bool& out);

  sqlite3* handle() { return db_; }

 private:
  explicit Database(sqlite3* db) : db_(db) {}
  Status exec(const char* sql, const char* what);
  // configure_for_checks() then configure_for_writes(): both. Returns ok or the error.
  Status configure(const DatabaseParams& params);
  // The settings under which open() checks a file before anything may write it: exclusive locking, cell
  // size checks, query_only and no checkpoint when the connection closes, so that a file found damaged is
  // moved aside exactly as it was. Returns ok or the error.
  Status configure_for_checks(const DatabaseParams& params);
  // Lifts query_only and switches to the service's journal (WAL, synchronous=FULL): the first writes to the
  // file, for a rollback-journal file its header. Returns ok or the error.
  Status configure_for_writes(const DatabaseParams& params);
  // The file's user_version, without writing: ok, kUnsupported (newer than this build) or kCorrupt (negative,
  // or 0 with tables present).
  Status read_schema_version(std::int64_t& version);
  // Brings a file of schema `version` (read_schema_version) to this build's. Returns ok or the error.
  Status migrate(std::int64_t version);
  // check() of a file of schema `version`: the tables up to that version. Returns as check().
  Status check_as_of(std::int64_t version);
  Status error(const char* what, int rc);
  // Ok when the file's user_version is this build's; kUnsupported (newer) or kCorrupt otherwise.
  Status expect_schema_version(const std::string& path);
  // error() as a function, for the row readers. Returns it; never fails.
  std::function<Status(const char*, int)> fail_with_sqlite_error();
  // for_each_game and for_each_game_of_player: `all` ignores `player`.
  Status games_where(bool all, cbr::PlayerId player, const std::function<void(const StoredGame&)>& visit);
  // A write transaction: BEGIN IMMEDIATE when constructed (begun() says whether it did), ROLLBACK when
  // destroyed unless commit() was called. Every write goes through one, so that no early return can leave a
  // transaction open.
  class Transaction {
   public:
    Transaction(Database& db, const char* what);
    ~Transaction();
    Transaction(const Transaction&) = delete;
    Transaction& operator=(const Transaction&) = delete;
    const Status& begun() const { return begun_; }
    // COMMIT; on failure the transaction is rolled back. Returns ok or the error.
    Status commit(const char* what);

   private:
    Database& db_;
    Status begun_;
    bool open_ = false;
  };
  Status commit(const char* what);
  void rollback();
  Status copy_verified_rows_from(Database& source, std::uint64_t& rows);
  // Inside a transaction: the case updates, the removals and (game != 0) the PSI sample of one period.
  // Returns ok or the error; the caller rolls back.
  Status write_period(GameId game, const PsiSample* psi, std::span<const CaseUpdate> cases,
                      std::span<const cbr::CaseId> removed);
  // Inside a transaction: applies every case log row to the cases table and empties the log. Returns ok or
  // the error; the caller rolls back.
  Status fold_case_log();

  int case_log_fold_rows_ = DatabaseParams{}.case_log_fold_rows;

  sqlite3* db_ = nullptr;
  int lock_fd_ = -1;  // PATH.lock, flocked exclusively by a writing Database, shared by a reader; or -1
};

}  // namespace robogame::store
