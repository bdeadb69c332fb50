#include "app/robogame/control_server.hpp"

#include <fcntl.h>
#include <grp.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "app/files/regular_file.hpp"
#include "app/robogame/control_protocol.hpp"

namespace robogame::app {
namespace {

std::string errno_text() {
  return std::strerror(errno);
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
      error = "control socket " + path + ": " + files::file_kind(st.st_mode) +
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
  listen_fd_ = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);  // accept never blocks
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
  if (listen(listen_fd_, kListenBacklog) != 0) {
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
  using Clock = std::chrono::steady_clock;
  for (;;) {
    // Slot 0: the stop pipe, slot 1: the listening socket (only while a client slot is free), then clients.
    std::array<pollfd, kMaxClients + 2> fds{};
    std::array<Client*, kMaxClients + 2> owner{};
    std::size_t count = 0;
    fds[count++] = {wake_pipe_[0], POLLIN, 0};
    bool slot_free = false;
    Clock::time_point earliest = Clock::time_point::max();
    for (Client& c : clients_) {
      if (c.fd < 0) {
        slot_free = true;
        continue;
      }
      owner[count] = &c;
      fds[count++] = {c.fd, POLLIN, 0};
      earliest = std::min(earliest, c.deadline);
    }
    const std::size_t listen_slot = count;
    if (slot_free) {
      fds[count++] = {listen_fd_, POLLIN, 0};
    }
    int timeout_ms = -1;
    if (earliest != Clock::time_point::max()) {
      const auto left = std::chrono::ceil<std::chrono::milliseconds>(earliest - Clock::now()).count();
      timeout_ms = static_cast<int>(std::max<long long>(left, 0));
    }
    if (poll(fds.data(), static_cast<nfds_t>(count), timeout_ms) < 0) {
      if (errno == EINTR) {
        continue;
      }
      break;
    }
    if ((fds[0].revents & POLLIN) != 0) {
      break;
    }
    for (std::size_t i = 1; i < listen_slot; ++i) {
      if (fds[i].revents != 0) {
        read_client(*owner[i]);
      }
    }
    const Clock::time_point now = Clock::now();
    for (Client& c : clients_) {
      if (c.fd >= 0 && now >= c.deadline) {
        finish(c,
               "error: no complete request line within " + std::to_string(kRequestTimeout.count()) + " ms");
      }
    }
    if (slot_free && (fds[listen_slot].revents & POLLIN) != 0) {
      accept_clients(now);
    }
  }
  for (Client& c : clients_) {
    drop(c);
  }
}

void ControlServer::accept_clients(std::chrono::steady_clock::time_point now) {
  for (Client& c : clients_) {
    if (c.fd >= 0) {
      continue;
    }
    const int fd = accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
    if (fd < 0) {
      return;  // EAGAIN: nobody else waiting (or a transient error; poll reports the next one)
    }
    c.fd = fd;
    c.used = 0;
    // One deadline per request, fixed here: bytes arriving slowly do not extend it.
    c.deadline = now + kRequestTimeout;
  }
}

void ControlServer::read_client(Client& c) {
  const ssize_t n = read(c.fd, c.buf.data() + c.used, c.buf.size() - c.used);
  if (n < 0) {
    if (errno != EAGAIN && errno != EINTR) {
      drop(c);
    }
    return;
  }
  if (n == 0) {
    // End of input without a newline: the request is what came (a client that shut down its write side).
    if (c.used == 0) {
      drop(c);
    } else {
      apply(c, std::string_view(c.buf.data(), c.used));
    }
    return;
  }
  c.used += static_cast<std::size_t>(n);
  const void* newline = std::memchr(c.buf.data(), '\n', c.used);
  if (newline != nullptr) {
    const auto len = static_cast<std::size_t>(static_cast<const char*>(newline) - c.buf.data());
    apply(c, std::string_view(c.buf.data(), len));
  } else if (c.used == c.buf.size()) {
    finish(c, "error: request longer than " + std::to_string(kMaxControlRequest) + " bytes");
  }
}

void ControlServer::apply(Client& c, std::string_view request) {
  // A client that closed its connection (ctl after its deadline) has given up: its request is not run.
  // POLLHUP means both directions are shut; a client that only shut its write side still wants the reply.
  pollfd pfd{c.fd, POLLIN, 0};
  if (poll(&pfd, 1, 0) > 0 && (pfd.revents & (POLLHUP | POLLERR)) != 0) {
    abandoned_.fetch_add(1, std::memory_order_relaxed);
    drop(c);
    return;
  }
  finish(c, handle_control_request(request, state_, copy_database_));
}

void ControlServer::finish(Client& c, const std::string& reply) {
  served_.fetch_add(1, std::memory_order_relaxed);
  std::string line = reply;
  line += '\n';
  // Non-blocking: a reply line is far below the socket buffer; a client that is gone loses it.
  if (send(c.fd, line.data(), line.size(), MSG_NOSIGNAL | MSG_DONTWAIT) !=
      static_cast<ssize_t>(line.size())) {
    replies_lost_.fetch_add(1, std::memory_order_relaxed);
  }
  drop(c);
}

void ControlServer::drop(Client& c) {
  if (c.fd >= 0) {
    close(c.fd);
    c.fd = -1;
  }
  c.used = 0;
}

}  // namespace robogame::app
