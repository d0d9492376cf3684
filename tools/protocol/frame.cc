#include "tools/protocol/frame.h"

namespace naowalk::protocol {

void EncodeFrameLength(uint32_t length, unsigned char out[kFramePrefixBytes]) {
  out[0] = static_cast<unsigned char>(length >> 24);
  out[1] = static_cast<unsigned char>(length >> 16);
  out[2] = static_cast<unsigned char>(length >> 8);
  out[3] = static_cast<unsigned char>(length);
}

uint32_t DecodeFrameLength(const unsigned char prefix[kFramePrefixBytes]) {
  return (uint32_t{prefix[0]} << 24) | (uint32_t{prefix[1]} << 16) | (uint32_t{prefix[2]} << 8) | prefix[3];
}

std::string EncodeFrame(std::string_view payload) {
  unsigned char prefix[kFramePrefixBytes];
  EncodeFrameLength(static_cast<uint32_t>(payload.size()), prefix);
  std::string out(reinterpret_cast<const char*>(prefix), kFramePrefixBytes);
  out += payload;
  return out;
}

void FrameDecoder::Feed(const char* data, size_t size) {
  // Drop what was returned before, so the buffer holds at most one frame and a piece.
  if (start_ > 0) {
    buffer_.erase(0, start_);
    start_ = 0;
  }
  buffer_.append(data, size);
}

FrameDecoder::Result FrameDecoder::Next(std::string_view* payload) {
  if (buffer_.size() - start_ < kFramePrefixBytes) return Result::kNeedMore;
  const uint32_t length = DecodeFrameLength(reinterpret_cast<const unsigned char*>(buffer_.data() + start_));
  if (length == 0 || length > max_) {
    oversized_ = length;
    return Result::kOversized;
  }
  if (buffer_.size() - start_ < kFramePrefixBytes + length) return Result::kNeedMore;
  *payload = std::string_view(buffer_).substr(start_ + kFramePrefixBytes, length);
  start_ += kFramePrefixBytes + length;
  return Result::kFrame;
}

}  // namespace naowalk::protocol
