// Fuzz target: GA / CMA-ES checkpoint bytes -> optimize::OptimizerState.
#include <stdexcept>
#include <string>

#include "tests/fuzz/fuzz_targets.h"
#include "tools/optimize/checkpoint.h"

namespace naowalk::fuzz {
namespace {

constexpr size_t kHeaderSize = 24;  // magic, payload length, checksum (checkpoint.h)

// FNV-1a 64 as checkpoint.h specifies it for the payload checksum.
uint64_t Fnv1a64(const std::string& s, size_t from) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (size_t i = from; i < s.size(); ++i) {
    h ^= static_cast<unsigned char>(s[i]);
    h *= 0x100000001b3ULL;
  }
  return h;
}

void PutU64(std::string& s, size_t at, uint64_t v) {
  for (int i = 0; i < 8; ++i) s[at + i] = static_cast<char>((v >> (8 * i)) & 0xff);
}

// Decodes `bytes`; a state that decodes must re-encode stably.
void DecodeAndCheck(const std::string& bytes) {
  optimize::OptimizerState state;
  try {
    state = optimize::DecodeCheckpoint(bytes, "fuzz_checkpoint.bin");
  } catch (const std::runtime_error&) {
    return;
  }
  const std::string encoded = optimize::EncodeCheckpoint(state);
  std::string again;
  try {
    again = optimize::EncodeCheckpoint(optimize::DecodeCheckpoint(encoded, "round_trip.bin"));
  } catch (const std::runtime_error& e) {
    OracleFailure(std::string("checkpoint: EncodeCheckpoint output is rejected: ") + e.what());
  }
  if (again != encoded) OracleFailure("checkpoint: encode/decode round trip is not stable");
}

}  // namespace

int FuzzCheckpoint(const uint8_t* data, size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  DecodeAndCheck(bytes);
  // The checksum stops almost every mutation at the header; fix it up to reach the payload.
  if (bytes.size() >= kHeaderSize) {
    PutU64(bytes, 8, bytes.size() - kHeaderSize);
    PutU64(bytes, 16, Fnv1a64(bytes, kHeaderSize));
    DecodeAndCheck(bytes);
  }
  return 0;
}

}  // namespace naowalk::fuzz

NAOWALK_FUZZ_ENTRY(FuzzCheckpoint)
