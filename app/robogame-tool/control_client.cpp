#include "app/robogame-tool/control_client.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace robogame::tool {

bool control_request(const std::string& socket_path, std::string request, std::string& reply,
                     std::string& error) {
  reply.clear();
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (socket_path.size() >= sizeof addr.sun_path) {
    error = "socket path too long: " + socket_path;
    return false;
  }
  std::memcpy(addr.sun_path, socket_path.c_str(), socket_path.size());
  // One deadline for the whole exchange: connecting (a full backlog waits), sending and the reply.
  const auto deadline = std::chrono::steady_clock::now() + kControlReplyTimeout;
  const int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    error = std::string("socket: ") + std::strerror(errno);
    return false;
  }
  // A Unix socket's connect waits for room in the listen backlog for at most the send timeout.
  const timeval connect_limit{kControlReplyTimeout.count() / 1000,
                              (kControlReplyTimeout.count() % 1000) * 1000};
  setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &connect_limit, sizeof connect_limit);
  if (connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    error = "cannot reach the service at " + socket_path + ": " +
            (errno == EAGAIN ? "it accepts no connection (backlog full)" : std::strerror(errno));
    close(fd);
    return false;
  }
  request += '\n';
  if (send(fd, request.data(), request.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(request.size())) {
    error = std::string("sending the request failed: ") + std::strerror(errno);
    close(fd);
    return false;
  }
  char buf[512];
  bool complete = false;
  while (!complete) {
    const auto left =
        std::chrono::ceil<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    pollfd pfd{fd, POLLIN, 0};
    if (left.count() <= 0 || poll(&pfd, 1, static_cast<int>(left.count())) <= 0) {
      // Give up: shutting the connection down tells the service that this request is withdrawn (it runs no
      // request whose client has closed). A reply already sent is still read, so a request that did run
      // is reported as done, not as failed.
      shutdown(fd, SHUT_RDWR);
      ssize_t n = 0;
      while ((n = recv(fd, buf, sizeof buf, MSG_DONTWAIT)) > 0) {
        reply.append(buf, static_cast<std::size_t>(n));
      }
      if (reply.find('\n') != std::string::npos) {
        break;
      }
      error = "no reply from the service within " + std::to_string(kControlReplyTimeout.count()) +
              " ms; the request was withdrawn";
      close(fd);
      return false;
    }
    const ssize_t n = read(fd, buf, sizeof buf);
    if (n <= 0) {
      break;
    }
    reply.append(buf, static_cast<std::size_t>(n));
    complete = reply.find('\n') != std::string::npos;
  }
  close(fd);
  while (!reply.empty() && reply.back() == '\n') {
    reply.pop_back();
  }
  return true;
}

}  // namespace robogame::tool
