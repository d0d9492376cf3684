// A raw client of naowalk serve's ports for the tests: frames out, frames in with a timeout.
#pragma once

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <string>
#include <string_view>

#include "tools/protocol/frame.h"

namespace naowalk::server::testing {

class RawClient {
 public:
  explicit RawClient(int port) {
    fd_ = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(static_cast<uint16_t>(port));
    EXPECT_EQ(connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof(a)), 0);
    const int one = 1;
    setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
  }
  ~RawClient() { Close(); }
  void Close() {
    if (fd_ >= 0) close(fd_);
    fd_ = -1;
  }
  void SendRaw(const std::string& bytes) {
    ASSERT_EQ(send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL), static_cast<ssize_t>(bytes.size()));
  }
  void Send(const std::string& payload) { SendRaw(protocol::EncodeFrame(payload)); }
  // The next frame, or "" after timeout_ms; `closed` when the server closed the connection.
  std::string Receive(int timeout_ms = 5000, bool* closed = nullptr) {
    std::string_view payload;
    for (;;) {
      if (frames_.Next(&payload) == protocol::FrameDecoder::Result::kFrame) return std::string(payload);
      pollfd p{fd_, POLLIN, 0};
      if (poll(&p, 1, timeout_ms) <= 0) return "";
      char chunk[65536];
      const ssize_t n = recv(fd_, chunk, sizeof(chunk), 0);
      if (n <= 0) {
        if (closed) *closed = true;
        return "";
      }
      frames_.Feed(chunk, static_cast<size_t>(n));
    }
  }

 private:
  int fd_ = -1;
  protocol::FrameDecoder frames_{1 << 20};
};

}  // namespace naowalk::server::testing
