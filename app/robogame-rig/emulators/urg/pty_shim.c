/* Preloaded into processes that open an emulated serial device (a pty) through libserialport 0.1.1, so that
 * the production code path runs unchanged against the emulator:
 *   - libserialport looks a port up under /sys/class/tty/<name>; devpts has no such entry. For
 *     /sys/class/tty/pts/N, __lxstat/lstat report a symlink and readlink names a USB ACM device.
 *   - sp_open and the port settings read and set the modem lines; ptys answer ENOTTY. Those four ioctls
 *     (TIOCMGET/TIOCMSET/TIOCMBIS/TIOCMBIC) are turned into success (TIOCMGET reports DSR and CTS).
 * Everything else is passed on untouched. Use: LD_PRELOAD=librobogame_pty_shim.so (with ASan, the ASan
 * runtime first: LD_PRELOAD=libasan.so.8:librobogame_pty_shim.so). Never loaded in production. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <stdarg.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

static const char kPtsPrefix[] = "/sys/class/tty/pts/";
static const char kFakeLink[] = "../../devices/pci0000:00/0000:00:14.0/usb1/1-1/1-1:1.0/tty/ttyACM0";

static int is_pts_sysfs(const char* path) {
  return path != NULL && strncmp(path, kPtsPrefix, sizeof kPtsPrefix - 1) == 0;
}

static void fake_link_stat(struct stat* st) {
  memset(st, 0, sizeof *st);
  st->st_mode = S_IFLNK | 0777;
  st->st_size = (off_t)(sizeof kFakeLink - 1);
}

int __lxstat(int ver, const char* path, struct stat* st) {
  if (is_pts_sysfs(path)) {
    fake_link_stat(st);
    return 0;
  }
  int (*real)(int, const char*, struct stat*) =
      (int (*)(int, const char*, struct stat*))dlsym(RTLD_NEXT, "__lxstat");
  if (real == NULL) {
    errno = ENOSYS;
    return -1;
  }
  return real(ver, path, st);
}

int lstat(const char* path, struct stat* st) {
  if (is_pts_sysfs(path)) {
    fake_link_stat(st);
    return 0;
  }
  int (*real)(const char*, struct stat*) = (int (*)(const char*, struct stat*))dlsym(RTLD_NEXT, "lstat");
  if (real == NULL) {
    errno = ENOSYS;
    return -1;
  }
  return real(path, st);
}

ssize_t readlink(const char* path, char* buf, size_t size) {
  if (is_pts_sysfs(path)) {
    size_t n = sizeof kFakeLink - 1;
    if (n > size) {
      n = size;
    }
    memcpy(buf, kFakeLink, n);
    return (ssize_t)n;
  }
  ssize_t (*real)(const char*, char*, size_t) =
      (ssize_t(*)(const char*, char*, size_t))dlsym(RTLD_NEXT, "readlink");
  if (real == NULL) {
    errno = ENOSYS;
    return -1;
  }
  return real(path, buf, size);
}

int ioctl(int fd, unsigned long request, ...) {
  va_list ap;
  va_start(ap, request);
  void* arg = va_arg(ap, void*);
  va_end(ap);
  int (*real)(int, unsigned long, void*) = (int (*)(int, unsigned long, void*))dlsym(RTLD_NEXT, "ioctl");
  if (real == NULL) {
    errno = ENOSYS;
    return -1;
  }
  const int saved = errno;
  int r = real(fd, request, arg);
  if (r == -1 && errno == ENOTTY &&
      (request == TIOCMGET || request == TIOCMSET || request == TIOCMBIS || request == TIOCMBIC)) {
    if (request == TIOCMGET && arg != NULL) {
      *(int*)arg = TIOCM_DSR | TIOCM_CTS;
    }
    errno = saved;
    r = 0;
  }
  return r;
}
