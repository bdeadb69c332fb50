#include "test/support/fault_vfs.hpp"

#include <fcntl.h>
#include <sqlite3.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "hal/store/io_vfs.hpp"

namespace robogame::store::testing {
namespace {

// What a write or truncate replaced, so a power cut can put it back.
struct UndoEntry {
  sqlite3_int64 offset = 0;
  std::vector<unsigned char> old_bytes;  // the bytes that were below the old end of file
  sqlite3_int64 old_size = 0;
};

struct State {
  sqlite3_vfs vfs{};
  sqlite3_vfs* base = nullptr;  // the counting VFS
  std::atomic<std::uint64_t> faults_injected{0};
  std::mutex mutex;  // guards everything below
  FaultPlan plan;
  std::uint64_t plan_writes = 0;
  std::uint64_t plan_syncs = 0;
  std::uint64_t plan_truncates = 0;
  bool power_off = false;
  std::map<std::string, std::vector<UndoEntry>> undo;  // by file path, entries since its last sync
};

State& state() {
  static State* s = new State();  // lives for the process: SQLite keeps a pointer to it
  return *s;
}

struct FaultFile {
  sqlite3_file base;
  sqlite3_file* real;  // the counting VFS's file, right after this struct
  std::string* path;   // owned; empty for files without a name (not tracked for power cuts)
};

FaultFile* as_fault(sqlite3_file* f) {
  return reinterpret_cast<FaultFile*>(f);
}

// Sets errno, and the store's record of it (SQLite keeps none for SQLITE_FULL), and returns `rc`.
int fail(int rc, int error) {
  errno = error;
  IoVfs::note_errno(error);
  return rc;
}

// Under the mutex: whether an operation of one kind fails now. A cut power fails everything with EIO; an
// armed FaultSpec fails with its errno (ENOSPC as `enospc_code`, anything else as `io_code`). Returns
// SQLITE_OK to go ahead, or the code to return.
int injected_failure(State& s, const FaultSpec& spec, std::uint64_t& seen, int io_code, int enospc_code) {
  if (s.power_off) {
    return fail(io_code, EIO);
  }
  const std::uint64_t index = seen++;
  if (spec.count > 0 && index >= spec.after && index < spec.after + spec.count) {
    s.faults_injected.fetch_add(1, std::memory_order_relaxed);
    return fail(spec.error == ENOSPC ? enospc_code : io_code, spec.error);
  }
  return SQLITE_OK;
}

// Puts every tracked file back to its content at its last sync. Called with the mutex held.
void cut_power(State& s) {
  s.power_off = true;
  for (auto& [path, entries] : s.undo) {
    if (entries.empty()) {
      continue;
    }
    const int fd = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
    if (fd < 0) {
      continue;  // deleted since: nothing to put back
    }
    for (auto it = entries.rbegin(); it != entries.rend(); ++it) {
      if (!it->old_bytes.empty()) {
        [[maybe_unused]] const ssize_t n =
            ::pwrite(fd, it->old_bytes.data(), it->old_bytes.size(), static_cast<off_t>(it->offset));
      }
      [[maybe_unused]] const int rc = ::ftruncate(fd, static_cast<off_t>(it->old_size));
    }
    ::fsync(fd);
    ::close(fd);
    entries.clear();
  }
}

// Records what [offset, offset + amount) currently holds before it is overwritten or truncated away.
void record_undo(State& s, FaultFile& f, sqlite3_int64 offset, sqlite3_int64 amount) {
  sqlite3_int64 size = 0;
  if (f.real->pMethods->xFileSize(f.real, &size) != SQLITE_OK) {
    size = 0;
  }
  UndoEntry entry;
  entry.offset = offset;
  entry.old_size = size;
  const sqlite3_int64 end = std::min(offset + amount, size);
  if (end > offset) {
    entry.old_bytes.resize(static_cast<std::size_t>(end - offset));
    f.real->pMethods->xRead(f.real, entry.old_bytes.data(), static_cast<int>(end - offset), offset);
  }
  s.undo[*f.path].push_back(std::move(entry));
}

int fault_close(sqlite3_file* file) {
  FaultFile* f = as_fault(file);
  const int rc = f->real->pMethods != nullptr ? f->real->pMethods->xClose(f->real) : SQLITE_OK;
  delete f->path;
  f->path = nullptr;
  return rc;
}

int fault_read(sqlite3_file* file, void* buffer, int amount, sqlite3_int64 offset) {
  FaultFile* f = as_fault(file);
  {
    std::lock_guard lock(state().mutex);
    if (state().power_off) {
      return fail(SQLITE_IOERR_READ, EIO);
    }
  }
  return f->real->pMethods->xRead(f->real, buffer, amount, offset);
}

int fault_write(sqlite3_file* file, const void* data, int amount, sqlite3_int64 offset) {
  FaultFile* f = as_fault(file);
  State& s = state();
  {
    std::lock_guard lock(s.mutex);
    if (!s.power_off && s.plan.power_cut_after_writes > 0 && s.plan_writes >= s.plan.power_cut_after_writes) {
      s.faults_injected.fetch_add(1, std::memory_order_relaxed);
      cut_power(s);  // this write and every later operation fail below
    }
    if (const int rc = injected_failure(s, s.plan.write, s.plan_writes, SQLITE_IOERR_WRITE, SQLITE_FULL);
        rc != SQLITE_OK) {
      return rc;
    }
    if (s.plan.power_cut_after_writes > 0 && !f->path->empty()) {
      record_undo(s, *f, offset, amount);
    }
  }
  return f->real->pMethods->xWrite(f->real, data, amount, offset);
}

int fault_truncate(sqlite3_file* file, sqlite3_int64 size) {
  FaultFile* f = as_fault(file);
  State& s = state();
  {
    std::lock_guard lock(s.mutex);
    if (const int rc = injected_failure(s, s.plan.truncate, s.plan_truncates, SQLITE_IOERR_TRUNCATE,
                                        SQLITE_IOERR_TRUNCATE);
        rc != SQLITE_OK) {
      return rc;
    }
    if (s.plan.power_cut_after_writes > 0 && !f->path->empty()) {
      sqlite3_int64 old_size = 0;
      if (f->real->pMethods->xFileSize(f->real, &old_size) == SQLITE_OK && old_size > size) {
        record_undo(s, *f, size, old_size - size);
      }
    }
  }
  return f->real->pMethods->xTruncate(f->real, size);
}

int fault_sync(sqlite3_file* file, int flags) {
  FaultFile* f = as_fault(file);
  State& s = state();
  std::lock_guard lock(s.mutex);  // held through the sync: a cut cannot slip in between
  if (const int rc = injected_failure(s, s.plan.sync, s.plan_syncs, SQLITE_IOERR_FSYNC, SQLITE_IOERR_FSYNC);
      rc != SQLITE_OK) {
    return rc;
  }
  const int rc = f->real->pMethods->xSync(f->real, flags);
  if (rc == SQLITE_OK && !f->path->empty()) {
    s.undo[*f->path].clear();  // durable from here on
  }
  return rc;
}

// The rest passes through to the counting VFS's file.
sqlite3_file* real(sqlite3_file* file) {
  return as_fault(file)->real;
}
int fault_file_size(sqlite3_file* file, sqlite3_int64* size) {
  return real(file)->pMethods->xFileSize(real(file), size);
}
int fault_lock(sqlite3_file* file, int level) {
  return real(file)->pMethods->xLock(real(file), level);
}
int fault_unlock(sqlite3_file* file, int level) {
  return real(file)->pMethods->xUnlock(real(file), level);
}
int fault_check_reserved(sqlite3_file* file, int* out) {
  return real(file)->pMethods->xCheckReservedLock(real(file), out);
}
int fault_file_control(sqlite3_file* file, int op, void* arg) {
  return real(file)->pMethods->xFileControl(real(file), op, arg);
}
int fault_sector_size(sqlite3_file* file) {
  return real(file)->pMethods->xSectorSize(real(file));
}
int fault_device_characteristics(sqlite3_file* file) {
  return real(file)->pMethods->xDeviceCharacteristics(real(file));
}
// Version 1, as the VFS it wraps: no shared memory, so WAL runs only in EXCLUSIVE locking mode.
const sqlite3_io_methods kFaultMethods = {
    1,
    fault_close,
    fault_read,
    fault_write,
    fault_truncate,
    fault_sync,
    fault_file_size,
    fault_lock,
    fault_unlock,
    fault_check_reserved,
    fault_file_control,
    fault_sector_size,
    fault_device_characteristics,
    nullptr,
    nullptr,
    nullptr,
    nullptr,
    nullptr,
    nullptr,
};

int vfs_open(sqlite3_vfs*, const char* name, sqlite3_file* file, int flags, int* out_flags) {
  State& s = state();
  FaultFile* f = as_fault(file);
  f->base.pMethods = nullptr;
  f->real = reinterpret_cast<sqlite3_file*>(f + 1);
  f->path = nullptr;
  {
    std::lock_guard lock(s.mutex);
    if (s.power_off) {
      return fail(SQLITE_CANTOPEN, EIO);
    }
  }
  const int rc = s.base->xOpen(s.base, name, f->real, flags, out_flags);
  if (rc != SQLITE_OK) {
    return rc;
  }
  f->path = new std::string(name != nullptr ? name : "");
  f->base.pMethods = &kFaultMethods;
  return SQLITE_OK;
}

int vfs_delete(sqlite3_vfs*, const char* name, int sync_dir) {
  State& s = state();
  {
    std::lock_guard lock(s.mutex);
    if (s.power_off) {
      return fail(SQLITE_IOERR_DELETE, EIO);
    }
    s.undo.erase(name);
  }
  return s.base->xDelete(s.base, name, sync_dir);
}

sqlite3_vfs* base_of(sqlite3_vfs*) {
  return state().base;
}
int vfs_access(sqlite3_vfs* v, const char* name, int flags, int* out) {
  return base_of(v)->xAccess(base_of(v), name, flags, out);
}
int vfs_full_pathname(sqlite3_vfs* v, const char* name, int n, char* out) {
  return base_of(v)->xFullPathname(base_of(v), name, n, out);
}
void* vfs_dl_open(sqlite3_vfs* v, const char* name) {
  return base_of(v)->xDlOpen(base_of(v), name);
}
void vfs_dl_error(sqlite3_vfs* v, int n, char* out) {
  base_of(v)->xDlError(base_of(v), n, out);
}
void (*vfs_dl_sym(sqlite3_vfs* v, void* handle, const char* symbol))(void) {
  return base_of(v)->xDlSym(base_of(v), handle, symbol);
}
void vfs_dl_close(sqlite3_vfs* v, void* handle) {
  base_of(v)->xDlClose(base_of(v), handle);
}
int vfs_randomness(sqlite3_vfs* v, int n, char* out) {
  return base_of(v)->xRandomness(base_of(v), n, out);
}
int vfs_sleep(sqlite3_vfs* v, int us) {
  return base_of(v)->xSleep(base_of(v), us);
}
int vfs_current_time(sqlite3_vfs* v, double* out) {
  return base_of(v)->xCurrentTime(base_of(v), out);
}
int vfs_get_last_error(sqlite3_vfs* v, int n, char* out) {
  return base_of(v)->xGetLastError(base_of(v), n, out);
}
int vfs_current_time_int64(sqlite3_vfs* v, sqlite3_int64* out) {
  return base_of(v)->xCurrentTimeInt64(base_of(v), out);
}

}  // namespace

FaultVfs& FaultVfs::instance() {
  static FaultVfs* instance = [] {
    State& s = state();
    s.base = sqlite3_vfs_find(IoVfs::counting().name());
    if (s.base == nullptr) {
      std::abort();
    }
    sqlite3_vfs& v = s.vfs;
    v.iVersion = 2;
    v.szOsFile = static_cast<int>(sizeof(FaultFile)) + s.base->szOsFile;
    v.mxPathname = s.base->mxPathname;
    v.zName = "robogame-fault";
    v.xOpen = vfs_open;
    v.xDelete = vfs_delete;
    v.xAccess = vfs_access;
    v.xFullPathname = vfs_full_pathname;
    v.xDlOpen = vfs_dl_open;
    v.xDlError = vfs_dl_error;
    v.xDlSym = vfs_dl_sym;
    v.xDlClose = vfs_dl_close;
    v.xRandomness = vfs_randomness;
    v.xSleep = vfs_sleep;
    v.xCurrentTime = vfs_current_time;
    v.xGetLastError = vfs_get_last_error;
    v.xCurrentTimeInt64 = vfs_current_time_int64;
    sqlite3_vfs_register(&v, 0);
    return new FaultVfs();
  }();
  return *instance;
}

const char* FaultVfs::name() const {
  return state().vfs.zName;
}

void FaultVfs::set_plan(const FaultPlan& plan) {
  State& s = state();
  std::lock_guard lock(s.mutex);
  s.plan = plan;
  s.plan_writes = 0;
  s.plan_syncs = 0;
  s.plan_truncates = 0;
  s.power_off = false;
  s.undo.clear();
}

bool FaultVfs::power_was_cut() const {
  std::lock_guard lock(state().mutex);
  return state().power_off;
}

std::uint64_t FaultVfs::faults_injected() const {
  return state().faults_injected.load(std::memory_order_relaxed);
}

}  // namespace robogame::store::testing
