#pragma once
// A SQLite VFS that wraps the platform's default one, counting what reaches the file system.
//
// Registered on first use as "robogame-count" (pass-through with counters; the store uses it by default so
// bytes written per game can be reported in production). The tests' fault and power-cut VFS
// (test/support/fault_vfs.hpp) wraps this one; none of that machinery is in production code.
//
// It keeps SQLite's WAL index (normally PATH-shm, memory-mapped beside the database, whose
// dirty pages the kernel writes back to the flash after each commit) in a file on tmpfs instead:
// wal_index_path(). Every process that opens the database through it (the service,
// robogame-tool) derives the same name and shares the index, with SQLite's locking protocol on it. PATH-shm
// itself stays empty; it is only locked, so that a program using SQLite's own VFS cannot write the file
// behind that index (docs/storage.md, "The WAL index on tmpfs").

#include <cstdint>
#include <string>

namespace robogame::store {

// The page size the kernel accounts writes in (Linux on every target we build for).
inline constexpr std::uint64_t kKernelPageBytes = 4096;

// Where the WAL indexes live: tmpfs on every Linux system, writable by every user, emptied at boot. Not a
// setting on purpose: two processes with different ideas of it would each use an index of their own for
// one file, which is how a WAL gets corrupted.
inline constexpr const char* kWalIndexDirectory = "/dev/shm";

struct IoCounters {
  std::uint64_t writes = 0;
  std::uint64_t bytes_written = 0;      // all files: database, WAL, journals (not the -shm memory map)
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

  // The WAL index of the database at `database_path`: kWalIndexDirectory/NAME-HASH-shm, NAME the file's
  // name, HASH a 64-bit FNV-1a of its absolute path (symbolic links resolved, as SQLite names it). Returns
  // the path; never fails.
  static std::string wal_index_path(const std::string& database_path);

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
