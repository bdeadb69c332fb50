#include "app/files/regular_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>

namespace robogame::files {
namespace {

const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) {
    return "a directory";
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
  return "not a plain file";
}

bool refuse_kind(mode_t mode, std::string_view what, std::string& error) {
  if (S_ISREG(mode)) {
    return false;
  }
  // Appended piece by piece: GCC 12 at -O3 reports a false -Wrestrict for "literal" + std::string.
  error = "the ";
  error += what;
  error += " is ";
  error += kind_of(mode);
  error += ", not a regular file";
  return true;
}

std::string too_large(std::string_view what, std::size_t max_bytes) {
  std::string out = "the ";
  out += what;
  out += " is larger than ";
  out += std::to_string(max_bytes);
  out += " bytes";
  return out;
}

std::string unreadable(std::string_view what) {
  std::string out = "cannot read the ";
  out += what;
  out += ": ";
  out += std::strerror(errno);
  return out;
}

}  // namespace

bool read_regular_file(const std::string& path, std::string_view what, std::size_t max_bytes,
                       std::string& text, std::string& error) {
  text.clear();
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    error = unreadable(what);
    return false;
  }
  // Checked before open(): opening a FIFO for reading blocks until a writer comes.
  if (refuse_kind(st.st_mode, what, error)) {
    return false;
  }
  // O_NONBLOCK and the second check cover a file swapped for a FIFO between stat() and open().
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK);
  if (fd < 0) {
    error = unreadable(what);
    return false;
  }
  bool ok = true;
  if (::fstat(fd, &st) != 0) {
    error = unreadable(what);
    ok = false;
  } else if (refuse_kind(st.st_mode, what, error)) {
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
      error = unreadable(what);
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
