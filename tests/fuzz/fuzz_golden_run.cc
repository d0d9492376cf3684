// Fuzz target: golden-run text -> loop::GoldenRun, and its text round trip.
#include <stdexcept>
#include <string>

#include "tests/fuzz/fuzz_targets.h"
#include "tools/loop/golden_run.h"

namespace naowalk::fuzz {

int FuzzGoldenRun(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  loop::GoldenRun run;
  try {
    run = loop::ParseGoldenRun(text, "fuzz_golden.csv");
  } catch (const std::runtime_error&) {
    return 0;
  }
  // What --golden writes must read back to the same run, and compare equal to it exactly.
  const std::string written = loop::GoldenRunToText(run);
  loop::GoldenRun again;
  try {
    again = loop::ParseGoldenRun(written, "round_trip.csv");
  } catch (const std::runtime_error& e) {
    OracleFailure(std::string("golden run: GoldenRunToText output is rejected: ") + e.what());
  }
  if (const auto difference = loop::FirstGoldenDifference(run, again, 0.0))
    OracleFailure("golden run: text round trip changed the run: " + *difference);
  if (loop::GoldenRunToText(again) != written) OracleFailure("golden run: text round trip changed the text");
  return 0;
}

}  // namespace naowalk::fuzz

NAOWALK_FUZZ_ENTRY(FuzzGoldenRun)
