// Fuzz target: world YAML -> sim::WorldConfig, and its YAML round trip.
#include <string>

#include "sim/world_config.h"
#include "tests/fuzz/fuzz_targets.h"

namespace naowalk::fuzz {

int FuzzWorldConfig(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  sim::WorldConfig config;
  try {
    config = sim::ParseWorldConfig(text, "fuzz_world.yaml");
  } catch (const sim::ConfigError&) {
    return 0;
  }
  // The effective configuration a run writes must read back to itself.
  const std::string yaml = sim::WorldConfigToYaml(config);
  std::string again;
  try {
    again = sim::WorldConfigToYaml(sim::ParseWorldConfig(yaml, "round_trip.yaml"));
  } catch (const sim::ConfigError& e) {
    OracleFailure(std::string("world config: WorldConfigToYaml output is rejected: ") + e.what());
  }
  if (again != yaml) OracleFailure("world config: YAML round trip changed the config:\n" + yaml + "---\n" + again);
  return 0;
}

}  // namespace naowalk::fuzz

NAOWALK_FUZZ_ENTRY(FuzzWorldConfig)
