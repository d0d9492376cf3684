#pragma once

// Full optimiser state after a generation, and its binary checkpoint format.
//
// checkpoint.bin layout (integers little-endian, doubles as IEEE-754 bit patterns):
//   8 bytes  magic "NWOPTCK3"
//   u64      payload length in bytes
//   u64      FNV-1a 64 checksum of the payload
//   payload  the fields of OptimizerState in declaration order
// Versions 1 ("NWOPTCK1", before HistoryRow had metrics) and 2 ("NWOPTCK2", before CMA-ES's
// noise handling) are still read: their history rows have no metrics (1), their CmaState no
// noise-handling fields (1, 2).

#include <cstdint>
#include <string>
#include <vector>

namespace naowalk::optimize {

// One line of history.csv.
struct HistoryRow {
  int generation = 0;
  double best = 0.0;
  double mean = 0.0;
  double worst = 0.0;
  // Evaluator calls done up to and including this generation.
  int64_t evaluations = 0;
  // Best candidate of this generation, in parameter units.
  std::vector<double> best_genome;
  // Per metric (EvaluationResult::metrics order, each a candidate's mean over its
  // repetitions): the best candidate's value, and the median and mean over the generation's
  // candidates. Empty in rows of a version 1 checkpoint.
  std::vector<double> best_metrics;
  std::vector<double> median_metrics;
  std::vector<double> mean_metrics;
};

// CMA-ES state in normalised [0, 1]^n coordinates (Hansen, "The CMA Evolution Strategy:
// A Tutorial", 2016). B and D are recomputed from C each generation, so they are not stored.
struct CmaState {
  std::vector<double> mean;     // m
  double sigma = 0.0;           // sigma, step size
  std::vector<double> C;        // covariance, row-major n x n
  std::vector<double> p_c;      // evolution path of C
  std::vector<double> p_sigma;  // conjugate evolution path of sigma
  // Uncertainty handling (OptimizerConfig::cma_noise): the smoothed rank-change measure
  // s_bar, and the evaluations per candidate it has set (a real; candidates get it rounded).
  double noise_s_bar = 0.0;
  double evaluations_per_candidate = 0.0;
};

struct OptimizerState {
  uint64_t fingerprint = 0;  // ConfigFingerprint of the run's configuration
  int generations_done = 0;
  int64_t evaluations = 0;  // evaluator calls so far
  std::string rng_state;    // Rng::SaveState()
  // Last evaluated generation, in parameter units, with mean fitness and mean metrics.
  std::vector<std::vector<double>> population;
  std::vector<double> fitness;
  std::vector<std::vector<double>> metrics;
  // Best candidate seen so far (earliest wins ties).
  bool has_best = false;
  std::vector<double> best_genome;
  double best_fitness = 0.0;
  std::vector<double> best_metrics;
  std::vector<HistoryRow> history;
  CmaState cma;  // empty for the GA
};

// Serialises a state into the checkpoint format above.
std::string EncodeCheckpoint(const OptimizerState& state);

// Parses and checks a checkpoint. Throws std::runtime_error "<where>: expected ..., got ..."
// for a wrong magic, a truncated or over-long file (length mismatch), a checksum mismatch
// or a malformed payload.
OptimizerState DecodeCheckpoint(const std::string& bytes, const std::string& where);

}  // namespace naowalk::optimize
