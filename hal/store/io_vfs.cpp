#include "hal/store/io_vfs.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <string>
#include <vector>

namespace robogame::store {

struct IoVfs::State {
  sqlite3_vfs vfs{};
  sqlite3_vfs* root = nullptr;
  std::string name;

  std::atomic<std::uint64_t> writes{0};
  std::atomic<std::uint64_t> bytes_written{0};
  std::atomic<std::uint64_t> db_bytes_written{0};
  std::atomic<std::uint64_t> wal_bytes_written{0};
  std::atomic<std::uint64_t> blocks_dirtied{0};
  std::atomic<std::uint64_t> syncs{0};
  std::atomic<std::uint64_t> truncates{0};
};

namespace {

thread_local int t_last_errno = 0;

// Remembers the errno of a failed operation (before later calls can overwrite it) and passes rc on.
int failed(int rc) {
  if (rc != SQLITE_OK && (rc & 0xFF) != SQLITE_BUSY && (rc & 0xFF) != SQLITE_LOCKED) {
    t_last_errno = errno != 0 ? errno : t_last_errno;
  }
  return rc;
}

enum class FileKind { kDatabase, kWal, kOther };

// What the wrapper keeps per open file beside SQLite's own state.
struct FileExtra {
  std::string path;  // empty for files without a name (temporary files)
  FileKind kind = FileKind::kOther;
  // Indices of the kernel-page-sized blocks written since the file's last xSync (clean before that).
  std::vector<std::uint64_t> dirty_blocks;
};

struct IoFile {
  sqlite3_file base;
  IoVfs::State* state;
  sqlite3_file* real;
  FileExtra* extra;  // owned; null only while xOpen fails
};

IoFile* as_io(sqlite3_file* f) {
  return reinterpret_cast<IoFile*>(f);
}

// Counts the blocks of [offset, offset + amount) that were clean, as the kernel's write_bytes would
// (io_vfs.hpp, IoCounters::blocks_dirtied).
void note_dirty(IoFile& f, sqlite3_int64 offset, int amount) {
  if (amount <= 0) {
    return;
  }
  const auto first = static_cast<std::uint64_t>(offset) / kKernelPageBytes;
  const auto last =
      (static_cast<std::uint64_t>(offset) + static_cast<std::uint64_t>(amount) - 1) / kKernelPageBytes;
  std::vector<std::uint64_t>& dirty = f.extra->dirty_blocks;
  for (std::uint64_t block = first; block <= last; ++block) {
    if (std::find(dirty.begin(), dirty.end(), block) == dirty.end()) {
      dirty.push_back(block);
      f.state->blocks_dirtied.fetch_add(1, std::memory_order_relaxed);
    }
  }
}

int io_close(sqlite3_file* file) {
  IoFile* f = as_io(file);
  const int rc = f->real->pMethods != nullptr ? f->real->pMethods->xClose(f->real) : SQLITE_OK;
  delete f->extra;
  f->extra = nullptr;
  return rc;
}

int io_read(sqlite3_file* file, void* buffer, int amount, sqlite3_int64 offset) {
  IoFile* f = as_io(file);
  const int rc = f->real->pMethods->xRead(f->real, buffer, amount, offset);
  return rc == SQLITE_IOERR_SHORT_READ ? rc : failed(rc);
}

int io_write(sqlite3_file* file, const void* data, int amount, sqlite3_int64 offset) {
  IoFile* f = as_io(file);
  IoVfs::State& s = *f->state;
  const int rc = f->real->pMethods->xWrite(f->real, data, amount, offset);
  if (rc == SQLITE_OK) {
    const auto bytes = static_cast<std::uint64_t>(amount);
    s.writes.fetch_add(1, std::memory_order_relaxed);
    s.bytes_written.fetch_add(bytes, std::memory_order_relaxed);
    if (f->extra->kind == FileKind::kDatabase) {
      s.db_bytes_written.fetch_add(bytes, std::memory_order_relaxed);
    } else if (f->extra->kind == FileKind::kWal) {
      s.wal_bytes_written.fetch_add(bytes, std::memory_order_relaxed);
    }
    note_dirty(*f, offset, amount);
  }
  return failed(rc);
}

int io_truncate(sqlite3_file* file, sqlite3_int64 size) {
  IoFile* f = as_io(file);
  IoVfs::State& s = *f->state;
  s.truncates.fetch_add(1, std::memory_order_relaxed);
  return failed(f->real->pMethods->xTruncate(f->real, size));
}

int io_sync(sqlite3_file* file, int flags) {
  IoFile* f = as_io(file);
  IoVfs::State& s = *f->state;
  const int rc = f->real->pMethods->xSync(f->real, flags);
  s.syncs.fetch_add(1, std::memory_order_relaxed);
  if (rc == SQLITE_OK) {
    f->extra->dirty_blocks.clear();  // written back: the next write dirties them again
  }
  return failed(rc);
}

int io_file_size(sqlite3_file* file, sqlite3_int64* size) {
  IoFile* f = as_io(file);
  return f->real->pMethods->xFileSize(f->real, size);
}
int io_lock(sqlite3_file* file, int level) {
  IoFile* f = as_io(file);
  return f->real->pMethods->xLock(f->real, level);
}
int io_unlock(sqlite3_file* file, int level) {
  IoFile* f = as_io(file);
  return f->real->pMethods->xUnlock(f->real, level);
}
int io_check_reserved(sqlite3_file* file, int* out) {
  IoFile* f = as_io(file);
  return f->real->pMethods->xCheckReservedLock(f->real, out);
}
int io_file_control(sqlite3_file* file, int op, void* arg) {
  IoFile* f = as_io(file);
  return f->real->pMethods->xFileControl(f->real, op, arg);
}
int io_sector_size(sqlite3_file* file) {
  IoFile* f = as_io(file);
  return f->real->pMethods->xSectorSize(f->real);
}
int io_device_characteristics(sqlite3_file* file) {
  IoFile* f = as_io(file);
  return f->real->pMethods->xDeviceCharacteristics(f->real);
}
// Version 1: no shared-memory methods, so SQLite runs WAL only in EXCLUSIVE locking mode, with the WAL index
// in the connection's heap (nothing of it reaches the flash), and no xFetch/xUnfetch, so SQLite never reads
// through a memory map that would bypass the counters.
const sqlite3_io_methods kIoMethods = {
    1,
    io_close,
    io_read,
    io_write,
    io_truncate,
    io_sync,
    io_file_size,
    io_lock,
    io_unlock,
    io_check_reserved,
    io_file_control,
    io_sector_size,
    io_device_characteristics,
    nullptr,
    nullptr,
    nullptr,
    nullptr,
    nullptr,
    nullptr,
};

IoVfs::State* state_of(sqlite3_vfs* vfs) {
  return static_cast<IoVfs::State*>(vfs->pAppData);
}

int vfs_open(sqlite3_vfs* vfs, const char* name, sqlite3_file* file, int flags, int* out_flags) {
  IoVfs::State* s = state_of(vfs);
  IoFile* f = as_io(file);
  f->base.pMethods = nullptr;
  f->state = s;
  f->real = reinterpret_cast<sqlite3_file*>(f + 1);
  f->extra = nullptr;
  const int rc = s->root->xOpen(s->root, name, f->real, flags, out_flags);
  if (rc != SQLITE_OK) {
    return rc;
  }
  try {
    f->extra = new FileExtra();
    f->extra->path = name != nullptr ? name : "";
  } catch (const std::bad_alloc&) {
    delete f->extra;
    f->extra = nullptr;
    f->real->pMethods->xClose(f->real);
    return SQLITE_NOMEM;
  }
  if ((flags & SQLITE_OPEN_MAIN_DB) != 0) {
    f->extra->kind = FileKind::kDatabase;
  } else if ((flags & SQLITE_OPEN_WAL) != 0) {
    f->extra->kind = FileKind::kWal;
  }
  f->base.pMethods = &kIoMethods;
  return SQLITE_OK;
}

int vfs_delete(sqlite3_vfs* vfs, const char* name, int sync_dir) {
  IoVfs::State* s = state_of(vfs);
  return s->root->xDelete(s->root, name, sync_dir);
}

int vfs_access(sqlite3_vfs* vfs, const char* name, int flags, int* out) {
  return state_of(vfs)->root->xAccess(state_of(vfs)->root, name, flags, out);
}
int vfs_full_pathname(sqlite3_vfs* vfs, const char* name, int n, char* out) {
  return state_of(vfs)->root->xFullPathname(state_of(vfs)->root, name, n, out);
}
void* vfs_dl_open(sqlite3_vfs* vfs, const char* name) {
  return state_of(vfs)->root->xDlOpen(state_of(vfs)->root, name);
}
void vfs_dl_error(sqlite3_vfs* vfs, int n, char* out) {
  state_of(vfs)->root->xDlError(state_of(vfs)->root, n, out);
}
void (*vfs_dl_sym(sqlite3_vfs* vfs, void* handle, const char* symbol))(void) {
  return state_of(vfs)->root->xDlSym(state_of(vfs)->root, handle, symbol);
}
void vfs_dl_close(sqlite3_vfs* vfs, void* handle) {
  state_of(vfs)->root->xDlClose(state_of(vfs)->root, handle);
}
int vfs_randomness(sqlite3_vfs* vfs, int n, char* out) {
  return state_of(vfs)->root->xRandomness(state_of(vfs)->root, n, out);
}
int vfs_sleep(sqlite3_vfs* vfs, int us) {
  return state_of(vfs)->root->xSleep(state_of(vfs)->root, us);
}
int vfs_current_time(sqlite3_vfs* vfs, double* out) {
  return state_of(vfs)->root->xCurrentTime(state_of(vfs)->root, out);
}
int vfs_get_last_error(sqlite3_vfs* vfs, int n, char* out) {
  const int root_errno = state_of(vfs)->root->xGetLastError(state_of(vfs)->root, n, out);
  return t_last_errno != 0 ? t_last_errno : root_errno;
}
int vfs_current_time_int64(sqlite3_vfs* vfs, sqlite3_int64* out) {
  return state_of(vfs)->root->xCurrentTimeInt64(state_of(vfs)->root, out);
}

IoVfs::State* make_state(const char* name) {
  auto* s = new IoVfs::State();  // lives for the process: SQLite keeps a pointer to it
  s->root = sqlite3_vfs_find(nullptr);
  if (s->root == nullptr) {
    std::abort();
  }
  s->name = name;
  sqlite3_vfs& v = s->vfs;
  v.iVersion = 2;
  v.szOsFile = static_cast<int>(sizeof(IoFile)) + s->root->szOsFile;
  v.mxPathname = s->root->mxPathname;
  v.zName = s->name.c_str();
  v.pAppData = s;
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
  return s;
}

}  // namespace

IoVfs& IoVfs::counting() {
  static IoVfs instance(make_state("robogame-count"));
  return instance;
}

int IoVfs::last_errno() {
  return t_last_errno;
}

void IoVfs::clear_last_errno() {
  t_last_errno = 0;
}

void IoVfs::note_errno(int error) {
  t_last_errno = error;
}

const char* IoVfs::name() const {
  return state_->name.c_str();
}

IoCounters IoVfs::counters() const {
  IoCounters c;
  c.writes = state_->writes.load(std::memory_order_relaxed);
  c.bytes_written = state_->bytes_written.load(std::memory_order_relaxed);
  c.db_bytes_written = state_->db_bytes_written.load(std::memory_order_relaxed);
  c.wal_bytes_written = state_->wal_bytes_written.load(std::memory_order_relaxed);
  c.blocks_dirtied = state_->blocks_dirtied.load(std::memory_order_relaxed);
  c.syncs = state_->syncs.load(std::memory_order_relaxed);
  c.truncates = state_->truncates.load(std::memory_order_relaxed);
  return c;
}

void IoVfs::reset_counters() {
  state_->writes = 0;
  state_->bytes_written = 0;
  state_->db_bytes_written = 0;
  state_->wal_bytes_written = 0;
  state_->blocks_dirtied = 0;
  state_->syncs = 0;
  state_->truncates = 0;
}

}  // namespace robogame::store
