#include "tools/optimize/checkpoint.h"

#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string_view>

#include "tools/common/fnv1a.h"

namespace naowalk::optimize {
namespace {

constexpr char kMagic[8] = {'N', 'W', 'O', 'P', 'T', 'C', 'K', '3'};
// Version 2: CmaState without the noise-handling fields.
constexpr char kMagicV2[8] = {'N', 'W', 'O', 'P', 'T', 'C', 'K', '2'};
// Version 1: history rows without metrics.
constexpr char kMagicV1[8] = {'N', 'W', 'O', 'P', 'T', 'C', 'K', '1'};
constexpr size_t kHeaderSize = 8 + 8 + 8;

std::string Hex(uint64_t v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

class Writer {
 public:
  void U64(uint64_t v) {
    for (int i = 0; i < 8; ++i) out_.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  }
  void I64(int64_t v) { U64(static_cast<uint64_t>(v)); }
  void F64(double v) {
    uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof(bits));
    U64(bits);
  }
  void Str(const std::string& s) {
    U64(s.size());
    out_ += s;
  }
  void Vec(const std::vector<double>& v) {
    U64(v.size());
    for (double x : v) F64(x);
  }
  void Mat(const std::vector<std::vector<double>>& m) {
    U64(m.size());
    for (const auto& v : m) Vec(v);
  }
  std::string& bytes() { return out_; }

 private:
  std::string out_;
};

class Reader {
 public:
  Reader(const std::string& bytes, size_t pos, std::string where)
      : bytes_(bytes), pos_(pos), where_(std::move(where)) {}
  uint64_t U64() {
    Need(8);
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<uint64_t>(static_cast<unsigned char>(bytes_[pos_ + i])) << (8 * i);
    pos_ += 8;
    return v;
  }
  int64_t I64() { return static_cast<int64_t>(U64()); }
  double F64() {
    const uint64_t bits = U64();
    double v = 0.0;
    std::memcpy(&v, &bits, sizeof(v));
    return v;
  }
  size_t Count(size_t element_size) {
    const uint64_t n = U64();
    if (element_size > 0 && n > (bytes_.size() - pos_) / element_size)
      Malformed("a count that fits the payload", std::to_string(n));
    return static_cast<size_t>(n);
  }
  std::string Str() {
    const size_t n = Count(1);
    std::string s = bytes_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  std::vector<double> Vec() {
    std::vector<double> v(Count(8));
    for (double& x : v) x = F64();
    return v;
  }
  std::vector<std::vector<double>> Mat() {
    std::vector<std::vector<double>> m(Count(8));
    for (auto& v : m) v = Vec();
    return m;
  }
  bool AtEnd() const { return pos_ == bytes_.size(); }
  [[noreturn]] void Malformed(const std::string& expected, const std::string& got) const {
    throw std::runtime_error(where_ + ": malformed checkpoint payload at byte " + std::to_string(pos_) + ": expected " +
                             expected + ", got " + got);
  }

 private:
  void Need(size_t n) const {
    if (bytes_.size() - pos_ < n) Malformed(std::to_string(n) + " more bytes", "end of payload");
  }
  const std::string& bytes_;
  size_t pos_;
  std::string where_;
};

}  // namespace

std::string EncodeCheckpoint(const OptimizerState& s) {
  Writer w;
  w.U64(s.fingerprint);
  w.I64(s.generations_done);
  w.I64(s.evaluations);
  w.Str(s.rng_state);
  w.Mat(s.population);
  w.Vec(s.fitness);
  w.Mat(s.metrics);
  w.U64(s.has_best ? 1 : 0);
  w.Vec(s.best_genome);
  w.F64(s.best_fitness);
  w.Vec(s.best_metrics);
  w.U64(s.history.size());
  for (const HistoryRow& r : s.history) {
    w.I64(r.generation);
    w.F64(r.best);
    w.F64(r.mean);
    w.F64(r.worst);
    w.I64(r.evaluations);
    w.Vec(r.best_genome);
    w.Vec(r.best_metrics);
    w.Vec(r.median_metrics);
    w.Vec(r.mean_metrics);
  }
  w.Vec(s.cma.mean);
  w.F64(s.cma.sigma);
  w.Vec(s.cma.C);
  w.Vec(s.cma.p_c);
  w.Vec(s.cma.p_sigma);
  w.F64(s.cma.noise_s_bar);
  w.F64(s.cma.evaluations_per_candidate);
  const std::string& payload = w.bytes();
  Writer header;
  header.bytes().append(kMagic, sizeof(kMagic));
  header.U64(payload.size());
  header.U64(common::Fnv1a64(payload));
  return header.bytes() + payload;
}

OptimizerState DecodeCheckpoint(const std::string& bytes, const std::string& where) {
  const bool v1 = bytes.size() >= kHeaderSize && std::memcmp(bytes.data(), kMagicV1, sizeof(kMagicV1)) == 0;
  const bool v2 = bytes.size() >= kHeaderSize && std::memcmp(bytes.data(), kMagicV2, sizeof(kMagicV2)) == 0;
  if (bytes.size() < kHeaderSize || (!v1 && !v2 && std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0))
    throw std::runtime_error(where + ": expected a naowalk checkpoint (magic NWOPTCK3, NWOPTCK2 or NWOPTCK1, " +
                             std::to_string(kHeaderSize) + "-byte header), got " + std::to_string(bytes.size()) +
                             " bytes without it (corrupt)");
  Reader header(bytes, 8, where);
  const uint64_t length = header.U64();
  const uint64_t checksum = header.U64();
  if (bytes.size() - kHeaderSize != length)
    throw std::runtime_error(where + ": expected " + std::to_string(length) + " payload bytes, got " +
                             std::to_string(bytes.size() - kHeaderSize) + " (truncated or corrupt)");
  const uint64_t actual = common::Fnv1a64(std::string_view(bytes).substr(kHeaderSize, length));
  if (actual != checksum)
    throw std::runtime_error(where + ": expected payload checksum " + Hex(checksum) + ", got " + Hex(actual) +
                             " (corrupt)");
  Reader r(bytes, kHeaderSize, where);
  OptimizerState s;
  s.fingerprint = r.U64();
  s.generations_done = static_cast<int>(r.I64());
  s.evaluations = r.I64();
  s.rng_state = r.Str();
  s.population = r.Mat();
  s.fitness = r.Vec();
  s.metrics = r.Mat();
  s.has_best = r.U64() != 0;
  s.best_genome = r.Vec();
  s.best_fitness = r.F64();
  s.best_metrics = r.Vec();
  s.history.resize(r.Count(8 * (v1 ? 6 : 9)));
  for (HistoryRow& row : s.history) {
    row.generation = static_cast<int>(r.I64());
    row.best = r.F64();
    row.mean = r.F64();
    row.worst = r.F64();
    row.evaluations = r.I64();
    row.best_genome = r.Vec();
    if (v1) continue;
    row.best_metrics = r.Vec();
    row.median_metrics = r.Vec();
    row.mean_metrics = r.Vec();
  }
  s.cma.mean = r.Vec();
  s.cma.sigma = r.F64();
  s.cma.C = r.Vec();
  s.cma.p_c = r.Vec();
  s.cma.p_sigma = r.Vec();
  if (!v1 && !v2) {
    s.cma.noise_s_bar = r.F64();
    s.cma.evaluations_per_candidate = r.F64();
  }
  if (!r.AtEnd()) r.Malformed("end of payload", "trailing bytes");
  return s;
}

}  // namespace naowalk::optimize
