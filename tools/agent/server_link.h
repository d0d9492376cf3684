// The TCP connection of one agent to an rcssserver3d: every message in either direction is a
// 4-byte big-endian length followed by that many bytes. Every wait is bounded by poll(), so a
// server that is not there, goes silent or stops half-way through a message is reported, never
// waited for.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace naowalk::agent {

// Thrown by ServerLink's constructor: one line naming host:port and what went wrong.
class AgentError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class LinkStatus {
  kOk,
  kTimeout,    // nothing (or not the whole message) within the timeout
  kClosed,     // the server closed the connection
  kOversized,  // the length prefix is 0 or more than the maximum
  kIoError,    // the socket failed otherwise
};

class ServerLink {
 public:
  // Connects to host:port (a name or a numeric address) within `timeout_ms`. Throws
  // AgentError when the name does not resolve, nobody listens or the connection times out.
  // `role` names what the port should accept, for the error ("agents", "monitors").
  ServerLink(const std::string& host, int port, int timeout_ms, size_t max_message_bytes, const char* role = "agents");
  ~ServerLink();
  ServerLink(const ServerLink&) = delete;
  ServerLink& operator=(const ServerLink&) = delete;

  // Sends one length-prefixed message. On failure returns the status and sets error().
  LinkStatus Send(std::string_view payload);
  // Receives one message into `payload` (its capacity is reused). A length prefix of 0 or more
  // than max_message_bytes is kOversized: the rest of the stream cannot be trusted then.
  LinkStatus Receive(std::string& payload);

  // Reads and drops every byte already received, without waiting: a monitor connection's
  // per-cycle state, which the server would otherwise pile up until its sends block. kClosed
  // if the server closed the connection. No allocation.
  LinkStatus Discard();

  const std::string& error() const { return error_; }
  const std::string& peer() const { return peer_; }  // "host:port"

 private:
  // Reads or writes exactly `size` bytes before the deadline (ms of CLOCK_MONOTONIC).
  LinkStatus ReadExactly(char* data, size_t size, long long deadline_ms, const char* what);
  LinkStatus WriteExactly(const char* data, size_t size, long long deadline_ms);
  int fd_ = -1;
  int timeout_ms_;
  size_t max_message_bytes_;
  std::string peer_;
  std::string error_;
};

}  // namespace naowalk::agent
