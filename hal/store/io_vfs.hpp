#pragma once
// A SQLite VFS that wraps the platform's default one, counting what reaches the file system.
//
// Registered on first use as "robogame-count" (pass-through with counters; the store uses it by default so
// bytes written per game can be reported in production). The tests' fault and power-cut VFS
// (test/support/fault_vfs.hpp) wraps this one; none of that machinery is in production code.
//
// It has no shared-memory methods: SQLite then runs the WAL only in EXCLUSIVE locking mode, with the WAL
// index in the connection's heap, so nothing of the index reaches the flash and no other process can open
// the file while a connection has it (docs/storage.md, "One process at a time").

#include <cstdint>
#include <string>

namespace robogame::store {

// The page size the kernel accounts writes in (Linux on every target we build for).
inline constexpr std::uint64_t kKernelPageBytes = 4096;

struct IoCounters {
  std::uint64_t writes = 0;
  std::uint64_t bytes_written = 0;      // all files: database, WAL, journals
  std::uint64_t db_bytes_written = 0;   // of them, the database file (checkpoints)
  std::uint64_t wal_bytes_written = 0;  // of them, the WAL
  // kKernelPageBytes blocks that a write found clean (never written, or written back by an xSync since):
  // what the kernel's write_bytes accounts for these files, since it charges a whole page each time a clean
  // page becomes dirty. Times kKernelPageBytes, it is the write-back traffic the files cause.
  std::uint64_t blocks_dirtied = 0;
  std::uint64_t syncs = 0;
  std::uint64_t truncates = 0;
};

class IoVfs {
 public:
  // The pass-through instance. Registered with SQLite on first call. Never fails (aborts only if SQLite
  // has no default VFS, which a working SQLite build always has).
  static IoVfs& counting();

  // Name to pass to sqlite3_open_v2. Never null.
  const char* name() const;
  // Returns a snapshot of the counters since the last reset_counters().
  IoCounters counters() const;
  void reset_counters();

  // errno of the last failed file operation on the calling thread through this VFS (or noted by a VFS
  // that wraps it), 0 when none since clear_last_errno(). SQLite itself keeps it only for some codes.
  static int last_errno();
  static void clear_last_errno();
  // Records `error` as the calling thread's last_errno(): for a VFS that wraps this one and fails an
  // operation itself (the tests' fault VFS). Never fails.
  static void note_errno(int error);

  struct State;  // implementation detail, shared with the C callbacks

  explicit IoVfs(State* state) : state_(state) {}

 private:
  State* state_;
};

}  // namespace robogame::store
