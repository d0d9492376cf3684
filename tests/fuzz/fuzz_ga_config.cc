// Fuzz target: ga.yaml text -> optimize::OptimizerConfig, and its YAML round trip.
#include <stdexcept>
#include <string>

#include "tests/fuzz/fuzz_targets.h"
#include "tools/optimize/optimizer_config.h"

namespace naowalk::fuzz {

int FuzzGaConfig(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  optimize::OptimizerConfig config;
  try {
    config = optimize::ParseOptimizerConfig(text, "fuzz_ga.yaml", {});
  } catch (const std::runtime_error&) {
    return 0;
  }
  // ToYaml is documented to read back to an equal config.
  const std::string yaml = optimize::ToYaml(config);
  std::string again;
  try {
    again = optimize::ToYaml(optimize::ParseOptimizerConfig(yaml, "round_trip.yaml", {}));
  } catch (const std::runtime_error& e) {
    OracleFailure(std::string("ga config: ToYaml output is rejected: ") + e.what());
  }
  if (again != yaml) OracleFailure("ga config: YAML round trip changed the config:\n" + yaml + "---\n" + again);
  return 0;
}

}  // namespace naowalk::fuzz

NAOWALK_FUZZ_ENTRY(FuzzGaConfig)
