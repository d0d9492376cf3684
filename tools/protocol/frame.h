// The one frame codec of SimSpark's TCP ports (agent and monitor), for the client's link
// (tools/agent/server_link.cc) and the server's listener (tools/server/): every message is a
// 4-byte big-endian length followed by that many bytes. Std only, no sockets.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace naowalk::protocol {

constexpr size_t kFramePrefixBytes = 4;

// The prefix of a payload of `length` bytes.
void EncodeFrameLength(uint32_t length, unsigned char out[kFramePrefixBytes]);
uint32_t DecodeFrameLength(const unsigned char prefix[kFramePrefixBytes]);

// Prefix and payload, ready to send (tests and one-off messages; the cycle writes both parts).
std::string EncodeFrame(std::string_view payload);

// Splits a byte stream into frames, whatever pieces it arrives in: Feed() the bytes received,
// then Next() until it returns false. A length of 0 or above `max_payload_bytes` is oversized:
// the stream cannot be trusted after it. The buffer is reused: no allocation once it has grown
// to the largest frame.
class FrameDecoder {
 public:
  explicit FrameDecoder(size_t max_payload_bytes) : max_(max_payload_bytes) {}
  void Feed(const char* data, size_t size);
  enum class Result { kFrame, kNeedMore, kOversized };
  // The next whole frame's payload in `payload` (valid until the next Feed or Next).
  Result Next(std::string_view* payload);
  // Bytes received but not yet returned in a frame (a message cut short when the peer closes).
  size_t pending_bytes() const { return buffer_.size() - start_; }
  // The length a kOversized prefix announced.
  uint32_t oversized_length() const { return oversized_; }
  void Reset() {
    buffer_.clear();
    start_ = 0;
  }

 private:
  size_t max_;
  std::string buffer_;
  size_t start_ = 0;
  uint32_t oversized_ = 0;
};

}  // namespace naowalk::protocol
