#include "app/files/regular_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <utility>

namespace robogame::files {
namespace {

std::string wrong_kind_cause(mode_t mode) {
  std::string cause = file_kind(mode);
  cause += ", not a regular file";
  return cause;
}

std::string too_large(std::string_view what, std::size_t max_bytes) {
  std::string out = "the ";
  out += what;
  out += " is larger than ";
  out += std::to_string(max_bytes);
  out += " bytes";
  return out;
}

std::string failure(std::string_view what, const OpenedFile& opened) {
  // Appended piece by piece: GCC 12 at -O3 reports a false -Wrestrict for "literal" + std::string.
  std::string out = opened.wrong_kind ? "the " : "cannot read the ";
  out += what;
  out += opened.wrong_kind ? " is " : ": ";
  out += opened.cause;
  return out;
}

OpenedFile failed(bool wrong_kind, std::string cause, int fd) {
  if (fd >= 0) {
    ::close(fd);
  }
  OpenedFile out;
  out.wrong_kind = wrong_kind;
  out.cause = std::move(cause);
  return out;
}

}  // namespace

const char* file_kind(mode_t mode) {
  if (S_ISREG(mode)) {
    return "a regular file";
  }
  if (S_ISDIR(mode)) {
    return "a directory";
  }
  if (S_ISLNK(mode)) {
    return "a symbolic link";
  }
  if (S_ISFIFO(mode)) {
    return "a FIFO";
  }
  if (S_ISCHR(mode)) {
    return "a character device";
  }
  if (S_ISBLK(mode)) {
    return "a block device";
  }
  if (S_ISSOCK(mode)) {
    return "a socket";
  }
  return "a file of unknown kind";
}

OpenedFile open_regular_file(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    return failed(false, std::strerror(errno), -1);
  }
  // Checked before open(): opening a FIFO for reading blocks until a writer comes.
  if (!S_ISREG(st.st_mode)) {
    return failed(true, wrong_kind_cause(st.st_mode), -1);
  }
  // O_NONBLOCK and the second check cover a file swapped for a FIFO between stat() and open().
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK);
  if (fd < 0) {
    return failed(false, std::strerror(errno), -1);
  }
  if (::fstat(fd, &st) != 0) {
    return failed(false, std::strerror(errno), fd);
  }
  if (!S_ISREG(st.st_mode)) {
    return failed(true, wrong_kind_cause(st.st_mode), fd);
  }
  // A regular file never blocks; the flag goes so that streaming readers see ordinary reads.
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags < 0 || ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) != 0) {
    return failed(false, std::strerror(errno), fd);
  }
  OpenedFile out;
  out.fd = fd;
  return out;
}

bool read_regular_file(const std::string& path, std::string_view what, std::size_t max_bytes,
                       std::string& text, std::string& error) {
  text.clear();
  const OpenedFile opened = open_regular_file(path);
  if (opened.fd < 0) {
    error = failure(what, opened);
    return false;
  }
  const int fd = opened.fd;
  struct stat st {};
  bool ok = true;
  if (::fstat(fd, &st) != 0) {
    error = failure(what, failed(false, std::strerror(errno), -1));
    ok = false;
  } else if (static_cast<std::uintmax_t>(st.st_size) > max_bytes) {
    error = too_large(what, max_bytes);
    ok = false;
  }
  // Read up to one byte past the cap: a file that grows after fstat() is still refused.
  char buf[16384];
  while (ok) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) {
      continue;
    }
    if (n < 0) {
      error = failure(what, failed(false, std::strerror(errno), -1));
      ok = false;
      break;
    }
    if (n == 0) {
      break;
    }
    if (text.size() + static_cast<std::size_t>(n) > max_bytes) {
      error = too_large(what, max_bytes);
      ok = false;
      break;
    }
    text.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  if (!ok) {
    text.clear();
  }
  return ok;
}

}  // namespace robogame::files
