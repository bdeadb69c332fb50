#include "hal/store/io_vfs.hpp"

#include <fcntl.h>
#include <sqlite3.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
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

// One connection's view of the WAL index (wal_index_path()): its own descriptors, so that its byte-range
// locks are open-file-description locks of its own, apart from every other connection's, in this process
// or another.
struct WalIndex {
  int fd = -1;        // the index on tmpfs
  int guard_fd = -1;  // PATH-shm beside the database, only ever locked (see take_guard)
  std::string path;
  std::vector<void*> regions;  // mapped in order, each `region_bytes` long
  std::size_t region_bytes = 0;
};

// What the wrapper keeps per open file beside SQLite's own state.
struct FileExtra {
  std::string path;  // empty for files without a name (temporary files)
  FileKind kind = FileKind::kOther;
  bool read_only = false;
  // Indices of the kernel-page-sized blocks written since the file's last xSync (clean before that).
  std::vector<std::uint64_t> dirty_blocks;
  WalIndex index;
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

void close_index(WalIndex& index, bool remove);

int io_close(sqlite3_file* file) {
  IoFile* f = as_io(file);
  if (f->extra != nullptr) {
    close_index(f->extra->index, false);  // SQLite unmaps first; this only covers a failed open
  }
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
// ---- The WAL index on tmpfs ----
// SQLite's own shared-memory methods map PATH-shm beside the database, and the kernel writes its dirty
// pages back to the flash after every commit (about 100 kB per game, more than the WAL itself). These keep
// the same index in a file on tmpfs instead (wal_index_path()), with the same protocol: byte-range locks
// at the offsets SQLite's unix VFS uses, and a dead-man switch byte whose exclusive lock tells the first
// connection that nobody else uses the index, so it empties it and SQLite rebuilds it from the WAL.

constexpr off_t kIndexLockBase = 120;  // first lock byte, as in SQLite's unix VFS
constexpr off_t kIndexDeadManSwitch = kIndexLockBase + SQLITE_SHM_NLOCK;

// Sets an open-file-description lock without waiting. Returns 0 or -1 with errno set (EAGAIN when held).
int ofd_lock(int fd, short type, off_t start, off_t length) {
  struct flock lock {};
  lock.l_type = type;
  lock.l_whence = SEEK_SET;
  lock.l_start = start;
  lock.l_len = length;
  return ::fcntl(fd, F_OFD_SETLK, &lock);
}

bool lock_was_busy(int e) {
  return e == EAGAIN || e == EACCES;
}

// Holds a shared lock on every lock byte of the PATH-shm that SQLite's own unix VFS would use. A program
// opening the database without this VFS (the sqlite3 shell) then cannot become a writer, checkpoint or
// rebuild that index (each needs an exclusive lock there), so it cannot change the file behind our index;
// it gets "database is locked". The file stays empty: locks are not data. Returns SQLITE_OK, SQLITE_BUSY
// when such a program is writing right now, or an I/O error.
int take_guard(FileExtra& extra, mode_t mode) {
  const std::string guard = extra.path + "-shm";
  int fd = ::open(guard.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0 && errno == ENOENT) {
    fd = ::open(guard.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, mode);
  }
  if (fd < 0) {
    // A reader that may not create it: no writer of ours has the file (a writer creates it first).
    return extra.read_only ? SQLITE_OK : failed(SQLITE_CANTOPEN);
  }
  if (ofd_lock(fd, F_RDLCK, kIndexLockBase, SQLITE_SHM_NLOCK + 1) != 0) {
    const int e = errno;
    ::close(fd);
    errno = e;
    return lock_was_busy(e) ? SQLITE_BUSY : failed(SQLITE_IOERR_LOCK);
  }
  extra.index.guard_fd = fd;
  return SQLITE_OK;
}

// Unmaps and closes this connection's view. The index file goes with the last user: when SQLite says so
// (`remove`: it holds the database exclusively), or when this connection can take the dead-man switch
// exclusively, i.e. nobody else has it (a reader closing last, or a writer whose checkpoint could not run).
// open_index() checks, under its lock, that the name still points at the file it opened, so an unlink
// here never splits the users between two files.
void close_index(WalIndex& index, bool remove) {
  for (void* region : index.regions) {
    ::munmap(region, index.region_bytes);
  }
  index.regions.clear();
  if (index.fd >= 0 && (remove || ofd_lock(index.fd, F_WRLCK, kIndexDeadManSwitch, 1) == 0)) {
    ::unlink(index.path.c_str());
  }
  for (int* fd : {&index.fd, &index.guard_fd}) {
    if (*fd >= 0) {
      ::close(*fd);
      *fd = -1;
    }
  }
}

// Whether `fd` is the file that `path` names now.
bool still_named(int fd, const std::string& path) {
  struct stat by_fd {};
  struct stat by_name {};
  return ::fstat(fd, &by_fd) == 0 && ::stat(path.c_str(), &by_name) == 0 && by_fd.st_dev == by_name.st_dev &&
         by_fd.st_ino == by_name.st_ino;
}

// Opens this connection's descriptor of the index and takes the dead-man switch shared, emptying the index
// first when nobody else uses it. Returns SQLITE_OK, SQLITE_BUSY (another connection is just initialising
// it), or an error with errno kept.
int open_index(IoFile& f) {
  FileExtra& extra = *f.extra;
  WalIndex& index = extra.index;
  struct stat db_stat {};
  if (::stat(extra.path.c_str(), &db_stat) != 0) {
    return failed(SQLITE_IOERR_FSTAT);
  }
  const mode_t mode = db_stat.st_mode & 0777;
  if (const int rc = take_guard(extra, mode); rc != SQLITE_OK) {
    return rc;
  }
  index.path = IoVfs::wal_index_path(extra.path);
  for (int attempt = 0; attempt < 100; ++attempt) {
    index.fd = ::open(index.path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, mode);
    if (index.fd < 0) {
      const int rc = failed(SQLITE_CANTOPEN);
      close_index(index, false);
      return rc;
    }
    if (::geteuid() == 0) {
      // root (an operator running the tool) must not leave an index the service's user cannot open.
      [[maybe_unused]] const int rc = ::fchown(index.fd, db_stat.st_uid, db_stat.st_gid);
    }
    int rc = SQLITE_OK;
    if (ofd_lock(index.fd, F_WRLCK, kIndexDeadManSwitch, 1) == 0) {
      // Nobody else has it open: whatever a crash left in it is stale.
      if (::ftruncate(index.fd, 0) != 0) {
        rc = failed(SQLITE_IOERR_SHMOPEN);
      }
    } else if (!lock_was_busy(errno)) {
      rc = failed(SQLITE_IOERR_LOCK);
    }
    if (rc == SQLITE_OK && ofd_lock(index.fd, F_RDLCK, kIndexDeadManSwitch, 1) != 0) {
      rc = lock_was_busy(errno) ? SQLITE_BUSY : failed(SQLITE_IOERR_LOCK);
    }
    if (rc != SQLITE_OK) {
      ::close(index.fd);
      index.fd = -1;
      close_index(index, false);
      return rc;
    }
    if (still_named(index.fd, index.path)) {
      return SQLITE_OK;
    }
    ::close(index.fd);  // the last user unlinked it between our open and our lock: take the new one
    index.fd = -1;
  }
  close_index(index, false);
  errno = EAGAIN;
  return failed(SQLITE_BUSY);
}

int io_shm_map(sqlite3_file* file, int region, int size, int extend, void volatile** out) {
  IoFile* f = as_io(file);
  WalIndex& index = f->extra->index;
  *out = nullptr;
  if (index.fd < 0) {
    if (const int rc = open_index(*f); rc != SQLITE_OK) {
      return rc;
    }
    index.region_bytes = static_cast<std::size_t>(size);
  }
  const auto bytes = static_cast<off_t>(index.region_bytes);
  while (index.regions.size() <= static_cast<std::size_t>(region)) {
    const off_t end = static_cast<off_t>(index.regions.size() + 1) * bytes;
    struct stat st {};
    if (::fstat(index.fd, &st) != 0) {
      return failed(SQLITE_IOERR_SHMSIZE);
    }
    if (st.st_size < end) {
      if (extend == 0) {
        return SQLITE_OK;  // not there yet, and SQLite did not ask for it
      }
      // Allocated, not just sized: a full tmpfs is an error here rather than a SIGBUS on first touch.
      if (const int e = ::posix_fallocate(index.fd, 0, end); e != 0) {
        errno = e;
        return failed(SQLITE_IOERR_SHMSIZE);
      }
    }
    void* p = ::mmap(nullptr, index.region_bytes, PROT_READ | PROT_WRITE, MAP_SHARED, index.fd, end - bytes);
    if (p == MAP_FAILED) {
      return failed(SQLITE_IOERR_SHMMAP);
    }
    index.regions.push_back(p);
  }
  *out = index.regions[static_cast<std::size_t>(region)];
  return SQLITE_OK;
}

int io_shm_lock(sqlite3_file* file, int offset, int n, int flags) {
  const WalIndex& index = as_io(file)->extra->index;
  if (index.fd < 0) {
    return SQLITE_IOERR_SHMLOCK;
  }
  short type = F_WRLCK;
  if ((flags & SQLITE_SHM_UNLOCK) != 0) {
    type = F_UNLCK;
  } else if ((flags & SQLITE_SHM_SHARED) != 0) {
    type = F_RDLCK;
  }
  if (ofd_lock(index.fd, type, kIndexLockBase + offset, n) != 0) {
    return lock_was_busy(errno) ? SQLITE_BUSY : failed(SQLITE_IOERR_SHMLOCK);
  }
  return SQLITE_OK;
}

void io_shm_barrier(sqlite3_file*) {
  std::atomic_thread_fence(std::memory_order_seq_cst);
}

int io_shm_unmap(sqlite3_file* file, int delete_flag) {
  close_index(as_io(file)->extra->index, delete_flag != 0);
  return SQLITE_OK;
}

// Version 2: no xFetch/xUnfetch, so SQLite never reads through a memory map that would bypass the counters.
const sqlite3_io_methods kIoMethods = {
    2,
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
    io_shm_map,
    io_shm_lock,
    io_shm_barrier,
    io_shm_unmap,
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
  f->extra->read_only = (flags & SQLITE_OPEN_READONLY) != 0;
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

std::string IoVfs::wal_index_path(const std::string& database_path) {
  // The name SQLite gives the file (absolute, symbolic links resolved), so every process derives the same.
  sqlite3_vfs* root = sqlite3_vfs_find(nullptr);
  std::vector<char> full(static_cast<std::size_t>(root != nullptr ? root->mxPathname : 0) + 1, '\0');
  std::string canonical = database_path;
  if (root != nullptr && root->xFullPathname(root, database_path.c_str(), static_cast<int>(full.size()),
                                             full.data()) == SQLITE_OK) {
    canonical = full.data();
  }
  std::uint64_t hash = 14695981039346656037ULL;  // FNV-1a, 64 bits
  for (const char c : canonical) {
    hash = (hash ^ static_cast<unsigned char>(c)) * 1099511628211ULL;
  }
  const auto slash = canonical.find_last_of('/');
  const std::string base = canonical.substr(slash == std::string::npos ? 0 : slash + 1, 64);
  char suffix[24];
  std::snprintf(suffix, sizeof suffix, "-%016llx-shm", static_cast<unsigned long long>(hash));
  return std::string(kWalIndexDirectory) + "/" + base + suffix;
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
