#include "tools/loop/scenario.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "sim/strict_yaml.h"
#include "sim/world_config.h"
#include "tools/common/summary.h"

namespace naowalk::loop {

using sim::ConfigError;
using sim::YamlReader;

bool IsWholeTicks(double seconds) {
  const double ticks = seconds / sim::kControlPeriodS;
  return ticks >= 1.0 - 1e-7 && std::abs(ticks - std::round(ticks)) * sim::kControlPeriodS <= 1e-9;
}

std::string WholeTicksExpected() {
  return "a whole number of " + common::FormatDouble(sim::kControlPeriodS) + " s control ticks (0.02, 0.04, ...)";
}

bool Scenario::HasParamsSteps() const {
  for (const CommandSegment& c : commands)
    if (c.x_from_params || c.y_from_params || c.theta_from_params) return true;
  return false;
}

StepCommand Scenario::CommandAt(double t_s) const {
  const CommandSegment* active = nullptr;
  for (const CommandSegment& c : commands)
    if (c.at_s <= t_s + 1e-9) active = &c;
  StepCommand command;
  if (!active) return command;
  command.walk = active->walk;
  command.step_x_m = active->step_x_m;
  command.step_y_m = active->step_y_m;
  command.step_theta_rad = active->step_theta_rad;
  return command;
}

Scenario ResolveParamsSteps(const Scenario& scenario, double step_x_m, double step_y_m, double step_theta_rad) {
  Scenario resolved = scenario;
  for (CommandSegment& c : resolved.commands) {
    if (c.x_from_params) c.step_x_m = step_x_m;
    if (c.y_from_params) c.step_y_m = step_y_m;
    if (c.theta_from_params) c.step_theta_rad = step_theta_rad;
    c.x_from_params = c.y_from_params = c.theta_from_params = false;
  }
  return resolved;
}

namespace {

// The one reader of a scenario file, for a file and for text alike.
Scenario ReadScenario(const sim::YamlDocument& document) {
  Scenario s;
  YamlReader r(document);
  r.Read("name", s.name);
  r.Read("description", s.description);
  r.Read("seconds", s.seconds, 0.02, 3600.0, "s");
  r.Read("params", s.params_file);
  r.Section("start", [&](YamlReader& st) {
    st.Read("x_m", s.start_x_m, -15, 15, "m");
    st.Read("y_m", s.start_y_m, -10, 10, "m");
    st.Read("yaw_rad", s.start_yaw_rad, -M_PI, M_PI, "rad");
  });
  r.Section("beam_noise", [&](YamlReader& b) {
    b.Read("xy_m", s.beam_noise_xy_m, 0, 0.5, "m");
    b.Read("yaw_rad", s.beam_noise_yaw_rad, 0, 1, "rad");
  });
  const bool has_objective = r.Has("objective");
  r.Section("objective", [&](YamlReader& o) {
    if (!has_objective) return;  // the paper's objective
    if (o.Has("direction_deg") == o.Has("turn"))
      throw ConfigError(o.Where("direction_deg") +
                        ": expected exactly one of direction_deg (a walking direction) or turn (left or "
                        "right) in objective, got " +
                        (o.Has("turn") ? "both" : "neither"));
    double deg = 0.0;
    std::string turn;
    o.Read("direction_deg", deg, -180, 180, "deg");
    o.Read("turn", turn, {"left", "right"});
    if (turn.empty()) {
      s.objective.kind = Objective::Kind::kDirection;
      s.objective.direction_rad = deg * M_PI / 180.0;
    } else {
      s.objective.kind = Objective::Kind::kTurn;
      s.objective.turn_sign = turn == "left" ? 1.0 : -1.0;
    }
  });
  // A step component is a number or "params", the walk parameters' step (CommandSegment).
  r.ReadSequence("commands", "a sequence of {at_s, walk, step_x_m, ...}", [&](YamlReader& c, size_t) {
    CommandSegment seg;
    c.Read("at_s", seg.at_s, 0, 3600, "s");
    c.Read("walk", seg.walk);
    seg.x_from_params = c.ReadNumberOr("step_x_m", "params", seg.step_x_m, -0.2, 0.2, "m");
    seg.y_from_params = c.ReadNumberOr("step_y_m", "params", seg.step_y_m, -0.2, 0.2, "m");
    seg.theta_from_params = c.ReadNumberOr("step_theta_rad", "params", seg.step_theta_rad, -1.0, 1.0, "rad");
    c.RejectUnknownKeys();
    if (!s.commands.empty() && seg.at_s <= s.commands.back().at_s)
      throw ConfigError(c.Where("at_s") + ": expected times in increasing order, got " +
                        common::FormatDouble(seg.at_s) + " after " + common::FormatDouble(s.commands.back().at_s));
    s.commands.push_back(seg);
  });
  r.ReadSequence("pushes", "a sequence of {at_s, force_n, duration_s}", [&](YamlReader& p, size_t) {
    Push push;
    std::vector<double> force{0, 0, 0};
    p.Read("at_s", push.at_s, 0, 3600, "s");
    p.Read("force_n", force, 3, -1e4, 1e4);
    p.Read("duration_s", push.duration_s, WholeTicksExpected() + " up to 10 s",
           [](double d) { return d <= 10.0 && IsWholeTicks(d); });
    push.force_n = Eigen::Vector3d(force[0], force[1], force[2]);
    s.pushes.push_back(push);
  });
  r.RejectUnknownKeys();
  if (s.commands.empty()) throw ConfigError(r.Where("commands") + ": expected at least one command, got none");
  return s;
}

}  // namespace

Scenario ParseScenario(const std::string& yaml_text, const std::string& source_name) {
  return ReadScenario(sim::ParseYamlText(yaml_text, source_name));
}

Scenario LoadScenario(const std::string& path) {
  Scenario s = ReadScenario(sim::LoadYamlFile(path));
  if (s.name.empty()) s.name = std::filesystem::path(path).stem().string();
  s.source_path = path;
  return s;
}

std::string ParamsPath(const Scenario& scenario, const std::string& configs_dir) {
  namespace fs = std::filesystem;
  if (scenario.params_file.empty()) return configs_dir + "/walk_default.yaml";
  const fs::path p(scenario.params_file);
  std::vector<std::string> tried;
  if (p.is_absolute()) {
    tried.push_back(p.string());
  } else {
    if (!scenario.source_path.empty()) tried.push_back((fs::path(scenario.source_path).parent_path() / p).string());
    tried.push_back((fs::path(configs_dir) / p).string());
  }
  std::error_code ec;
  for (const std::string& candidate : tried)
    if (fs::is_regular_file(candidate, ec)) return candidate;
  std::string list;
  for (const std::string& candidate : tried) list += (list.empty() ? "" : ", ") + candidate;
  const std::string where = scenario.source_path.empty() ? "scenario " + scenario.name : scenario.source_path;
  throw ConfigError(where + ": params: expected a readable walk parameter file, got " +
                    sim::QuoteInput(scenario.params_file) + " (tried " + list + ")");
}

std::string ConfigFilePath(const std::string& configs_dir, const std::string& name) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(name, ec) || name.find('/') != std::string::npos) return name;
  fs::path in_configs = fs::path(configs_dir) / name;
  if (!in_configs.has_extension()) in_configs += ".yaml";
  return fs::exists(in_configs, ec) ? in_configs.string() : name;
}

std::vector<std::string> ShippedScenarioNames(const std::string& configs_dir) {
  std::error_code ec;
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(configs_dir + "/scenarios", ec))
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string ScenarioPath(const std::string& configs_dir, const std::string& name) {
  const std::string dir = configs_dir + "/scenarios";
  const std::string path = dir + "/" + name + ".yaml";
  if (std::filesystem::exists(path)) return path;
  if (name.find('/') != std::string::npos || name.find(".yaml") != std::string::npos) return name;  // a file
  std::string known;
  for (const auto& n : ShippedScenarioNames(configs_dir)) known += (known.empty() ? "" : ", ") + n;
  throw ConfigError("--scenario: expected one of {" + known + "} or a scenario file, got " + sim::QuoteInput(name));
}

}  // namespace naowalk::loop
