#pragma once
// A SQLite VFS that wraps the platform's default one, counting what reaches the file system and, in its
// fault-injecting instance, failing operations on request.
//
// Two instances are registered on first use: "robogame-count" (pass-through with counters; the store uses it
// by default so bytes written per game can be reported in production) and "robogame-fault" (the same plus
// the knobs of FaultPlan; only tests arm it). Power cut emulation: after N writes, every file is put back to
// the content it had at its last successful xSync (everything not synced is dropped) and every later
// operation fails, as if the power had gone and the process were still trying. Directory entries are not
// modelled: a created or deleted file stays created or deleted.
//
// Both instances keep SQLite's WAL index (normally PATH-shm, memory-mapped beside the database, whose
// dirty pages the kernel writes back to the flash after each commit) in a file on tmpfs instead:
// wal_index_path(). Every process that opens the database through either instance (the service,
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
  std::uint64_t faults_injected = 0;
};

// One kind of failure: after `after` successful operations of that kind (counted since set_plan), the next
// `count` operations fail with `error` (EIO, ENOSPC, ...). count == 0 disables the fault.
struct FaultSpec {
  std::uint64_t after = 0;
  std::uint64_t count = 0;
  int error = 0;
};

struct FaultPlan {
  FaultSpec write;
  FaultSpec sync;
  FaultSpec truncate;
  // When > 0: the write after this many writes cuts the power (see above). 0 = never.
  std::uint64_t power_cut_after_writes = 0;
};

class IoVfs {
 public:
  // The pass-through instance. Registered with SQLite on first call. Never fails (aborts only if SQLite
  // has no default VFS, which a working SQLite build always has).
  static IoVfs& counting();
  // The fault-injecting instance, for tests. Same contract as counting().
  static IoVfs& fault();

  // Name to pass to sqlite3_open_v2. Never null.
  const char* name() const;
  // Returns a snapshot of the counters since the last reset_counters().
  IoCounters counters() const;
  void reset_counters();

  // Arms `plan`, resetting the operation counts the plan is measured against and restoring power.
  void set_plan(const FaultPlan& plan);
  // Disarms every fault and restores power (files stay as the cut left them).
  void clear_faults() { set_plan(FaultPlan{}); }
  // Returns true once an armed power cut has happened (until the next set_plan).
  bool power_was_cut() const;

  // The WAL index of the database at `database_path`: kWalIndexDirectory/NAME-HASH-shm, NAME the file's
  // name, HASH a 64-bit FNV-1a of its absolute path (symbolic links resolved, as SQLite names it). Returns
  // the path; never fails.
  static std::string wal_index_path(const std::string& database_path);

  // errno of the last failed file operation on the calling thread through either instance (injected or
  // real), 0 when none since clear_last_errno(). SQLite itself keeps it only for some error codes.
  static int last_errno();
  static void clear_last_errno();

  struct State;  // implementation detail, shared with the C callbacks

  explicit IoVfs(State* state) : state_(state) {}

 private:
  State* state_;
};

}  // namespace robogame::store
