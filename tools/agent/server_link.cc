#include "tools/agent/server_link.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

#include "tools/protocol/frame.h"

namespace naowalk::agent {
namespace {

long long NowMs() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<long long>(t.tv_sec) * 1000 + t.tv_nsec / 1000000;
}

// Waits for `events` on fd until the deadline; returns >0 ready, 0 timeout, <0 error.
int WaitFor(int fd, short events, long long deadline_ms) {
  for (;;) {
    const long long left = deadline_ms - NowMs();
    if (left <= 0) return 0;
    pollfd p{fd, events, 0};
    const int rc = poll(&p, 1, static_cast<int>(left));
    if (rc < 0 && errno == EINTR) continue;
    return rc;
  }
}

std::string Seconds(int ms) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g s", ms / 1000.0);
  return text;
}

}  // namespace

ServerLink::ServerLink(const std::string& host, int port, int timeout_ms, size_t max_message_bytes, const char* role)
    : timeout_ms_(timeout_ms), max_message_bytes_(max_message_bytes), peer_(host + ":" + std::to_string(port)) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  const int rc = getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &found);
  if (rc != 0 || !found) throw AgentError(peer_ + ": expected a resolvable host, got " + gai_strerror(rc));
  std::string why = "no address";
  const long long deadline = NowMs() + timeout_ms_;
  for (addrinfo* a = found; a && fd_ < 0; a = a->ai_next) {
    const int fd = socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) {
      why = std::strerror(errno);
      continue;
    }
    int err = connect(fd, a->ai_addr, a->ai_addrlen) == 0 ? 0 : errno;
    if (err == EINPROGRESS) {
      const int ready = WaitFor(fd, POLLOUT, deadline);
      socklen_t len = sizeof(err);
      if (ready == 0) {
        err = ETIMEDOUT;
      } else if (ready < 0 || getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len) != 0) {
        err = errno;
      }
    }
    if (err == 0) {
      // One small message per cycle, each awaited by the other side: no Nagle delay.
      const int one = 1;
      setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
      fd_ = fd;
    } else {
      why = err == ETIMEDOUT ? "no answer within " + Seconds(timeout_ms_) : std::strerror(err);
      close(fd);
    }
  }
  freeaddrinfo(found);
  if (fd_ < 0)
    throw AgentError(peer_ + ": expected an rcssserver3d accepting " + role + ", got " + why +
                     " (is the server running, on this port?)");
}

ServerLink::~ServerLink() {
  if (fd_ >= 0) close(fd_);
}

LinkStatus ServerLink::WriteExactly(const char* data, size_t size, long long deadline_ms) {
  while (size > 0) {
    const ssize_t n = send(fd_, data, size, MSG_NOSIGNAL);
    if (n > 0) {
      data += n;
      size -= static_cast<size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      const int ready = WaitFor(fd_, POLLOUT, deadline_ms);
      if (ready == 0) {
        error_ = "the server took no data for " + Seconds(timeout_ms_);
        return LinkStatus::kTimeout;
      }
      if (ready > 0) continue;
    }
    if (errno == EPIPE || errno == ECONNRESET) {
      error_ = "the server closed the connection";
      return LinkStatus::kClosed;
    }
    error_ = std::string("sending failed: ") + std::strerror(errno);
    return LinkStatus::kIoError;
  }
  return LinkStatus::kOk;
}

LinkStatus ServerLink::ReadExactly(char* data, size_t size, long long deadline_ms, const char* what) {
  size_t done = 0;
  while (done < size) {
    const ssize_t n = recv(fd_, data + done, size - done, 0);
    if (n > 0) {
      done += static_cast<size_t>(n);
      continue;
    }
    if (n == 0 || (n < 0 && errno == ECONNRESET)) {
      error_ = done == 0 && std::strcmp(what, "length prefix") == 0
                   ? "the server closed the connection"
                   : "the server closed the connection inside a message (" + std::to_string(done) + " of " +
                         std::to_string(size) + " bytes of its " + what + ")";
      return LinkStatus::kClosed;
    }
    if (errno == EINTR) continue;
    if (errno == EAGAIN || errno == EWOULDBLOCK) {
      const int ready = WaitFor(fd_, POLLIN, deadline_ms);
      if (ready == 0) {
        error_ = "the server sent nothing for " + Seconds(timeout_ms_) +
                 (done > 0 || std::strcmp(what, "length prefix") != 0 ? " (inside a message)" : "") +
                 " (timeout; a sync-mode server waits for every agent's (syn))";
        return LinkStatus::kTimeout;
      }
      if (ready > 0) continue;
    }
    error_ = std::string("receiving failed: ") + std::strerror(errno);
    return LinkStatus::kIoError;
  }
  return LinkStatus::kOk;
}

LinkStatus ServerLink::Discard() {
  char scratch[16384];
  for (;;) {
    const ssize_t n = recv(fd_, scratch, sizeof(scratch), MSG_DONTWAIT);
    if (n > 0) continue;
    if (n == 0 || (n < 0 && errno == ECONNRESET)) {
      error_ = "the server closed the connection";
      return LinkStatus::kClosed;
    }
    if (errno == EINTR) continue;
    if (errno == EAGAIN || errno == EWOULDBLOCK) return LinkStatus::kOk;
    error_ = std::string("receiving failed: ") + std::strerror(errno);
    return LinkStatus::kIoError;
  }
}

LinkStatus ServerLink::Send(std::string_view payload) {
  unsigned char prefix[protocol::kFramePrefixBytes];
  protocol::EncodeFrameLength(static_cast<uint32_t>(payload.size()), prefix);
  const long long deadline = NowMs() + timeout_ms_;
  const LinkStatus status = WriteExactly(reinterpret_cast<const char*>(prefix), sizeof(prefix), deadline);
  if (status != LinkStatus::kOk) return status;
  return WriteExactly(payload.data(), payload.size(), deadline);
}

LinkStatus ServerLink::Receive(std::string& payload) {
  const long long deadline = NowMs() + timeout_ms_;
  unsigned char prefix[protocol::kFramePrefixBytes];
  LinkStatus status = ReadExactly(reinterpret_cast<char*>(prefix), sizeof(prefix), deadline, "length prefix");
  if (status != LinkStatus::kOk) return status;
  const uint32_t length = protocol::DecodeFrameLength(prefix);
  if (length == 0 || length > max_message_bytes_) {
    error_ = "expected a length prefix of 1.." + std::to_string(max_message_bytes_) + " bytes, got " +
             std::to_string(length);
    return LinkStatus::kOversized;
  }
  payload.resize(length);
  return ReadExactly(payload.data(), length, deadline, "payload");
}

}  // namespace naowalk::agent
