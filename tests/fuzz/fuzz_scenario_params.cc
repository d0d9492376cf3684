// Fuzz target: the same YAML text as a scenario, as walk parameters and as a noise file.
#include <string>

#include "sim/world_config.h"
#include "tests/fuzz/fuzz_targets.h"
#include "tools/loop/noise_file.h"
#include "tools/loop/scenario.h"
#include "tools/loop/walk_params_file.h"
#include "walk/walk_params.h"

namespace naowalk::fuzz {
namespace {

void CheckScenario(const loop::Scenario& s) {
  if (s.commands.empty()) OracleFailure("scenario: parsed with no commands");
  for (size_t i = 1; i < s.commands.size(); ++i)
    if (!(s.commands[i].at_s > s.commands[i - 1].at_s))
      OracleFailure("scenario: command times not increasing at index " + std::to_string(i));
  // CommandAt over the whole run, "params" entries resolved from the defaults.
  const walk::WalkParams params;
  const loop::Scenario resolved = loop::ResolveParamsSteps(s, params);
  if (resolved.HasParamsSteps()) OracleFailure("scenario: \"params\" steps left after ResolveParamsSteps");
  for (double t = 0.0; t <= s.seconds; t += s.seconds / 8) resolved.CommandAt(t);
}

}  // namespace

int FuzzScenarioParams(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    CheckScenario(loop::ParseScenario(text, "fuzz_scenario.yaml"));
  } catch (const sim::ConfigError&) {
  }

  try {
    const loop::NoiseConfig noise = loop::ParseNoiseConfig(text, "fuzz_noise.yaml");
    const std::string yaml = loop::NoiseConfigToYaml(noise);
    std::string again;
    try {
      again = loop::NoiseConfigToYaml(loop::ParseNoiseConfig(yaml, "round_trip.yaml"));
    } catch (const sim::ConfigError& e) {
      OracleFailure(std::string("noise: NoiseConfigToYaml output is rejected: ") + e.what());
    }
    if (again != yaml) OracleFailure("noise: YAML round trip changed the noise:\n" + yaml + "---\n" + again);
  } catch (const sim::ConfigError&) {
  }

  walk::WalkParams params;
  try {
    params = loop::ParseWalkParams(text, "fuzz_walk.yaml");
  } catch (const sim::ConfigError&) {
    return 0;
  }
  const std::string yaml = loop::WalkParamsToYaml(params);
  std::string again;
  try {
    again = loop::WalkParamsToYaml(loop::ParseWalkParams(yaml, "round_trip.yaml"));
  } catch (const sim::ConfigError& e) {
    OracleFailure(std::string("walk params: WalkParamsToYaml output is rejected: ") + e.what());
  }
  if (again != yaml) OracleFailure("walk params: YAML round trip changed the parameters:\n" + yaml + "---\n" + again);
  return 0;
}

}  // namespace naowalk::fuzz

NAOWALK_FUZZ_ENTRY(FuzzScenarioParams)
