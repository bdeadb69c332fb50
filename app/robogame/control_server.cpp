#include "app/robogame/control_server.hpp"

#include <fcntl.h>
#include <grp.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "app/robogame/control_protocol.hpp"

namespace robogame::app {
namespace {

constexpr int kClientTimeoutMs = 1000;

std::string errno_text() {
  return std::strerror(errno);
}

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
  return "a device file";
}

enum class Probe { kNobody, kAnswers, kUnknown };

// Whether a process accepts connections on the socket at `addr`. Non-blocking, so a full backlog (EAGAIN)
// counts as an answer instead of a wait.
Probe probe(const sockaddr_un& addr) {
  const int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd < 0) {
    return Probe::kUnknown;
  }
  const int rc = connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr);
  const int err = errno;
  close(fd);
  if (rc == 0 || err == EAGAIN || err == EINPROGRESS) {
    return Probe::kAnswers;
  }
  if (err == ECONNREFUSED) {
    return Probe::kNobody;
  }
  errno = err;
  return Probe::kUnknown;
}

}  // namespace

ControlStart ControlServer::start(const ControlServerParams& params, std::string& error) {
  const std::string& path = params.socket_path;
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (path.empty() || path.size() >= sizeof addr.sun_path || path.find('\0') != std::string::npos) {
    static_assert(sizeof addr.sun_path == 108, "the message below names 107 bytes");
    error = "control socket path is empty, longer than 107 bytes or holds a NUL: '" + path + "'";
    return ControlStart::kFailed;
  }
  std::memcpy(addr.sun_path, path.c_str(), path.size());
  // Only a socket that nobody answers on is removed (one left by a killed run). A regular file there may be
  // the database or the configuration given the same name by mistake.
  struct stat st {};
  if (lstat(path.c_str(), &st) == 0) {
    if (!S_ISSOCK(st.st_mode)) {
      error = "control socket " + path + ": " + file_kind(st.st_mode) +
              " is there, not a socket; it is left alone (check [control] socket)";
      return ControlStart::kFailed;
    }
    switch (probe(addr)) {
      case Probe::kAnswers:
        error = "control socket " + path + ": another robogame instance is answering on it";
        return ControlStart::kInUse;
      case Probe::kUnknown:
        error = "control socket " + path + ": cannot tell whether another instance uses it (" + errno_text() +
                "); it is left alone";
        return ControlStart::kFailed;
      case Probe::kNobody:
        if (unlink(path.c_str()) != 0 && errno != ENOENT) {
          error = "control socket " + path + ": cannot remove the stale socket: " + errno_text();
          return ControlStart::kFailed;
        }
        break;
    }
  } else if (errno != ENOENT) {
    error = "control socket " + path + ": " + errno_text();
    return ControlStart::kFailed;
  }
  listen_fd_ = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (listen_fd_ < 0) {
    error = "control socket: " + errno_text();
    return ControlStart::kFailed;
  }
  // Create the socket with no permissions for others from the start, then open it up to mode.
  const mode_t old_umask = umask(0177);
  const int bound = bind(listen_fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr);
  umask(old_umask);
  if (bound != 0) {
    // EADDRINUSE: another process bound the path since the check above. Nothing of ours to remove.
    error = "control socket " + path + ": " + errno_text();
    stop();
    return ControlStart::kFailed;
  }
  // From here the file is ours: remember which one it is, so that stop() removes exactly that one.
  path_ = path;
  if (lstat(path.c_str(), &st) == 0) {
    bound_dev_ = st.st_dev;
    bound_ino_ = st.st_ino;
  }
  if (listen(listen_fd_, 4) != 0) {
    error = "control socket " + path + ": " + errno_text();
    stop();
    return ControlStart::kFailed;
  }
  if (!params.group.empty()) {
    const group* g = getgrnam(params.group.c_str());
    if (g == nullptr) {
      error = "control socket: no group named '" + params.group + "'";
      stop();
      return ControlStart::kFailed;
    }
    if (chown(path_.c_str(), static_cast<uid_t>(-1), g->gr_gid) != 0) {
      error = "control socket: chown to group " + params.group + ": " + errno_text();
      stop();
      return ControlStart::kFailed;
    }
  }
  if (chmod(path_.c_str(), static_cast<mode_t>(params.mode)) != 0) {
    error = "control socket: chmod: " + errno_text();
    stop();
    return ControlStart::kFailed;
  }
  if (pipe2(wake_pipe_, O_CLOEXEC) != 0) {
    error = "control socket: pipe: " + errno_text();
    stop();
    return ControlStart::kFailed;
  }
  thread_ = std::thread([this] { serve(); });
  return ControlStart::kListening;
}

void ControlServer::stop() {
  if (thread_.joinable()) {
    const char byte = 'q';
    [[maybe_unused]] const ssize_t n = write(wake_pipe_[1], &byte, 1);
    thread_.join();
  }
  for (int* fd : {&listen_fd_, &wake_pipe_[0], &wake_pipe_[1]}) {
    if (*fd >= 0) {
      close(*fd);
      *fd = -1;
    }
  }
  if (!path_.empty()) {
    struct stat st {};
    if (lstat(path_.c_str(), &st) == 0 && S_ISSOCK(st.st_mode) && st.st_dev == bound_dev_ &&
        st.st_ino == bound_ino_) {
      unlink(path_.c_str());
    }
    path_.clear();
  }
}

void ControlServer::serve() {
  for (;;) {
    pollfd fds[2] = {{listen_fd_, POLLIN, 0}, {wake_pipe_[0], POLLIN, 0}};
    if (poll(fds, 2, -1) < 0) {
      if (errno == EINTR) {
        continue;
      }
      return;
    }
    if ((fds[1].revents & POLLIN) != 0) {
      return;
    }
    if ((fds[0].revents & POLLIN) != 0) {
      const int client = accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
      if (client >= 0) {
        handle_client(client);
        close(client);
      }
    }
  }
}

void ControlServer::handle_client(int client) {
  // Read one line; a slow or silent client is dropped after the timeout, a long line is refused.
  char buf[kMaxControlRequest + 1];
  std::size_t used = 0;
  std::string reply;
  for (;;) {
    pollfd pfd{client, POLLIN, 0};
    if (poll(&pfd, 1, kClientTimeoutMs) <= 0) {
      reply = "error: no complete request line within 1 s";
      break;
    }
    const ssize_t n = read(client, buf + used, sizeof buf - used);
    if (n <= 0) {
      reply = used == 0 ? "" : handle_control_request(std::string_view(buf, used), state_);
      break;
    }
    used += static_cast<std::size_t>(n);
    const void* newline = std::memchr(buf, '\n', used);
    if (newline != nullptr) {
      const auto len = static_cast<std::size_t>(static_cast<const char*>(newline) - buf);
      reply = handle_control_request(std::string_view(buf, len), state_);
      break;
    }
    if (used == sizeof buf) {
      reply = "error: request longer than " + std::to_string(kMaxControlRequest) + " bytes";
      break;
    }
  }
  if (reply.empty()) {
    return;
  }
  ++served_;
  reply += '\n';
  [[maybe_unused]] const ssize_t n = send(client, reply.data(), reply.size(), MSG_NOSIGNAL);
}

}  // namespace robogame::app
