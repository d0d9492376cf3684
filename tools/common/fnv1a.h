// 64-bit FNV-1a over bytes: the one byte hash of the tools (configuration fingerprints,
// checkpoint checksums, the agent's trajectory hash). Header-only.
#pragma once

#include <cstdint>
#include <string_view>

namespace naowalk::common {

constexpr uint64_t kFnv1aOffset = 0xcbf29ce484222325ull;

// Continues the hash `h` over `bytes`; start from kFnv1aOffset.
inline uint64_t Fnv1a64(std::string_view bytes, uint64_t h = kFnv1aOffset) {
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ull;
  }
  return h;
}

}  // namespace naowalk::common
