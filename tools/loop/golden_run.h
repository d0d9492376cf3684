// A golden run: the ground-truth trajectory of one `naowalk walk`, recorded with --golden and
// compared bit for bit (or within a tolerance) with --check. The file is text:
//
//   # naowalk golden run
//   # fell: false                       the four summary lines, each exactly once
//   # steps: 64
//   # sim_time_s: 10
//   # trajectory_hash: b89ae17f00b708a0   16 hex digits
//   t,torso_x,torso_y,torso_z,torso_qw,torso_qx,torso_qy,torso_qz,com_x,com_y,com_z
//   0.02,-10.000036411265635,...        one row of 11 finite numbers per tick, t increasing
//
// Numbers are written with the fewest digits that read back to the same double, so an exact
// check compares doubles bit for bit.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace naowalk::loop {

inline constexpr std::array<const char*, 11> kGoldenColumns = {
    "t", "torso_x", "torso_y", "torso_z", "torso_qw", "torso_qx", "torso_qy", "torso_qz", "com_x", "com_y", "com_z"};

struct GoldenRun {
  using Row = std::array<double, kGoldenColumns.size()>;
  bool fell = false;
  int64_t steps = 0;
  double sim_time_s = 0.0;
  uint64_t trajectory_hash = 0;
  std::vector<Row> rows;
};

// Reads the text format above. Throws std::runtime_error "<source>:<line>: expected ..., got
// ..." on anything else: a missing or repeated summary line, an unknown one, a wrong column
// header, a row with the wrong number of fields, a non-finite or unparsable number, or a time
// that does not increase.
GoldenRun ParseGoldenRun(const std::string& text, const std::string& source);

// The text format above; ParseGoldenRun(GoldenRunToText(run)) equals run.
std::string GoldenRunToText(const GoldenRun& run);

// The first difference of `run` from `golden`, as one line naming the tick and quantity, or
// nothing if they agree. tolerance 0 compares every value and the trajectory hash exactly;
// a positive tolerance allows |golden - run| <= tolerance per value and ignores the hash.
// fell and steps must always agree, and so must the number of ticks.
std::optional<std::string> FirstGoldenDifference(const GoldenRun& golden, const GoldenRun& run, double tolerance);

}  // namespace naowalk::loop
