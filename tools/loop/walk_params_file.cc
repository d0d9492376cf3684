#include "tools/loop/walk_params_file.h"

#include <exception>

#include "sim/strict_yaml.h"

namespace naowalk::loop {
namespace {

using sim::ConfigError;
using sim::YamlReader;

// The one reader of a walk parameter file, for a file and for text alike: every field of
// walk::WalkParamFields() with its range, then WalkParams::Validate's cross-field checks.
walk::WalkParams ReadWalkParams(const sim::YamlDocument& document) {
  walk::WalkParams params;
  YamlReader r(document);
  for (const walk::ParamField& field : walk::WalkParamFields()) {
    double value = field.Get(params);
    if (field.bool_member) {
      bool v = value != 0.0;
      r.Read(field.name, v);
      value = v ? 1.0 : 0.0;
    } else if (field.int_member) {
      int v = static_cast<int>(value);
      r.Read(field.name, v, static_cast<int>(field.min), static_cast<int>(field.max));
      value = v;
    } else {
      r.Read(field.name, value, field.min, field.max, field.unit);
    }
    field.Set(params, value);
  }
  r.RejectUnknownKeys();
  try {
    params.Validate();
  } catch (const std::exception& e) {
    throw ConfigError(document.source() + ": " + e.what());
  }
  return params;
}

}  // namespace

Scenario ResolveParamsSteps(const Scenario& scenario, const walk::WalkParams& params) {
  return ResolveParamsSteps(scenario, params.step_x_m, params.step_y_m, params.step_theta_rad);
}

walk::WalkParams LoadWalkParams(const std::string& path) { return ReadWalkParams(sim::LoadYamlFile(path)); }

walk::WalkParams ParseWalkParams(const std::string& yaml_text, const std::string& source_name) {
  return ReadWalkParams(sim::ParseYamlText(yaml_text, source_name));
}

std::string WalkParamsToYaml(const walk::WalkParams& params) {
  sim::YamlWriter w;
  for (const walk::ParamField& field : walk::WalkParamFields()) {
    if (field.bool_member)
      w.Key(field.name, field.Get(params) != 0.0);
    else if (field.int_member)
      w.Key(field.name, static_cast<int>(field.Get(params)));
    else
      w.Key(field.name, field.Get(params));
  }
  return w.Finish();
}

}  // namespace naowalk::loop
