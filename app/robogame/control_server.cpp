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

}  // namespace

bool ControlServer::start(const ControlServerParams& params, std::string& error) {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (params.socket_path.empty() || params.socket_path.size() >= sizeof addr.sun_path) {
    error = "control socket path is empty or too long: '" + params.socket_path + "'";
    return false;
  }
  std::memcpy(addr.sun_path, params.socket_path.c_str(), params.socket_path.size());
  listen_fd_ = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (listen_fd_ < 0) {
    error = "control socket: " + errno_text();
    return false;
  }
  unlink(params.socket_path.c_str());  // a socket file left by a killed run
  // Create the socket with no permissions for others from the start, then open it up to mode.
  const mode_t old_umask = umask(0177);
  const int bound = bind(listen_fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr);
  umask(old_umask);
  if (bound != 0 || listen(listen_fd_, 4) != 0) {
    error = "control socket " + params.socket_path + ": " + errno_text();
    stop();
    return false;
  }
  path_ = params.socket_path;
  if (!params.group.empty()) {
    const group* g = getgrnam(params.group.c_str());
    if (g == nullptr) {
      error = "control socket: no group named '" + params.group + "'";
      stop();
      return false;
    }
    if (chown(path_.c_str(), static_cast<uid_t>(-1), g->gr_gid) != 0) {
      error = "control socket: chown to group " + params.group + ": " + errno_text();
      stop();
      return false;
    }
  }
  if (chmod(path_.c_str(), static_cast<mode_t>(params.mode)) != 0) {
    error = "control socket: chmod: " + errno_text();
    stop();
    return false;
  }
  if (pipe2(wake_pipe_, O_CLOEXEC) != 0) {
    error = "control socket: pipe: " + errno_text();
    stop();
    return false;
  }
  thread_ = std::thread([this] { serve(); });
  return true;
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
    unlink(path_.c_str());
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
