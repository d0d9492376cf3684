#include "tools/loop/walk_params_file.h"

#include <exception>

#include "sim/strict_yaml.h"

namespace naowalk::loop {

using sim::ConfigError;
using sim::YamlReader;

Scenario ResolveParamsSteps(const Scenario& scenario, const walk::WalkParams& params) {
  return ResolveParamsSteps(scenario, params.step_x_m, params.step_y_m, params.step_theta_rad);
}

walk::WalkParams ParseWalkParams(const std::string& yaml_text, const std::string& source) {
  const YAML::Node root = sim::ParseYamlText(yaml_text, source);
  walk::WalkParams params;
  YamlReader r(root, source, "");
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
    throw ConfigError(source + ": " + e.what());
  }
  return params;
}

walk::WalkParams LoadWalkParams(const std::string& path) {
  const YAML::Node root = sim::LoadYamlFile(path);
  return ParseWalkParams(YAML::Dump(root), path);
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
