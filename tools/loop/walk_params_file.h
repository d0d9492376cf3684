// The paper engine's walk parameters as files (configs/walk_*.yaml), and a scenario's "params"
// steps taken from them. Apart from scenario.h so that the controller seam and the closed loop
// need nothing of walk/.
#pragma once

#include <string>

#include "tools/loop/scenario.h"
#include "walk/walk_params.h"

namespace naowalk::loop {

// Walk parameters from YAML: keys are the WalkParams field names (walk::WalkParamFields()),
// every value range-checked; missing keys keep the defaults. Unknown keys, wrong types,
// out-of-range values and sets WalkParams::Validate refuses throw sim::ConfigError naming the
// file (`source_name` for text) and the key. The file is read and parsed once.
walk::WalkParams LoadWalkParams(const std::string& path);
walk::WalkParams ParseWalkParams(const std::string& yaml_text, const std::string& source_name);
// The parameters as YAML, every field written, that ParseWalkParams reads back to equal values.
std::string WalkParamsToYaml(const walk::WalkParams& params);

// ResolveParamsSteps with the walk parameters' step_x_m, step_y_m and step_theta_rad.
Scenario ResolveParamsSteps(const Scenario& scenario, const walk::WalkParams& params);

}  // namespace naowalk::loop
