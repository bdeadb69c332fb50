#pragma once
// A SQLite VFS for tests that fails file operations on request and emulates power cuts. It wraps the
// store's counting VFS ("robogame-count", hal/store/io_vfs.hpp), so a store opened on it runs in EXCLUSIVE
// locking mode (no shared memory) and is counted exactly as in production; only what the tests need is added
// here, beside the tests, and none of it is in the production VFS.
//
// Power cut: the write after N writes puts every file back to the content it had at its last successful
// xSync (everything not synced is dropped), and every later operation fails with EIO, as if the power had
// gone and the process were still trying. Directory entries are not modelled: a created or deleted file
// stays created or deleted.

#include <cstdint>

namespace robogame::store::testing {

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

class FaultVfs {
 public:
  // The instance, registered with SQLite as "robogame-fault" on first call. Never fails (aborts when the
  // counting VFS cannot be registered, which a working SQLite build never does).
  static FaultVfs& instance();

  // Name to pass as DatabaseParams::vfs. Never null.
  const char* name() const;
  // Arms `plan`, resetting the operation counts the plan is measured against and restoring power.
  void set_plan(const FaultPlan& plan);
  // Disarms every fault and restores power (files stay as the cut left them).
  void clear_faults() { set_plan(FaultPlan{}); }
  // Returns true once an armed power cut has happened (until the next set_plan).
  bool power_was_cut() const;
  // Failures injected since the process started (power cuts included).
  std::uint64_t faults_injected() const;

 private:
  FaultVfs() = default;
};

}  // namespace robogame::store::testing
