// A walking experiment: where the robot starts, what it is commanded when, what pushes it,
// and how long it runs. Kept in configs/scenarios/<name>.yaml.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "tools/loop/step_command.h"

namespace naowalk::loop {

// From `at_s` until the next entry the controller gets this command. A step component read
// as "params" in the file is marked *_from_params: it stands for the walk parameters' step
// (step_x_m, ...), so an optimiser can tune the step itself, and ResolveParamsSteps puts that
// value in before a run.
struct CommandSegment {
  double at_s = 0.0;
  bool walk = false;
  double step_x_m = 0.0, step_y_m = 0.0, step_theta_rad = 0.0;
  bool x_from_params = false, y_from_params = false, theta_from_params = false;
};

// A constant force on the torso for `duration_s` (an impulse of force * duration). The episode
// applies it on every control tick that starts in [at_s, at_s + duration_s), so duration_s must
// be a whole number of ticks (IsWholeTicks) for the impulse to be force * duration; the readers
// and the episode refuse any other.
struct Push {
  double at_s = 0.0;
  Eigen::Vector3d force_n = Eigen::Vector3d::Zero();
  double duration_s = 0.1;
};

// What a run is scored on (ScenarioFitness). kPaper: the paper's forward test, -|dX| + |dY|.
// kDirection: progress along a field direction minus the sideways deviation from it. kTurn:
// the heading turned one way (left or right) minus the torso's displacement. A fall adds 100.
struct Objective {
  enum class Kind { kPaper, kDirection, kTurn };
  Kind kind = Kind::kPaper;
  double direction_rad = 0.0;  // kDirection: field direction, 0 = +x, pi/2 = +y (left)
  double turn_sign = 1.0;      // kTurn: +1 left (counter-clockwise), -1 right
};

struct Scenario {
  std::string name;
  std::string description;
  double seconds = 10.0;
  double start_x_m = 0.0, start_y_m = 0.0, start_yaw_rad = 0.0;
  // Uniform start-pose noise, as SimSpark's beam noise (±0.05 m, ±10 deg there).
  double beam_noise_xy_m = 0.0, beam_noise_yaw_rad = 0.0;
  std::vector<CommandSegment> commands;
  std::vector<Push> pushes;
  Objective objective;
  // Default walk parameters as the file's `params:` key spells it (see ParamsPath).
  std::string params_file;
  // The file LoadScenario read; empty for ParseScenario.
  std::string source_path;

  // Whether a command segment still has a "params" step component (ResolveParamsSteps).
  bool HasParamsSteps() const;
  // The command in force at time t (s): the last segment with at_s <= t (a stand command before
  // the first). Reads each segment's step values as they are, so "params" entries must have
  // been resolved (ClosedLoop::Run throws otherwise).
  StepCommand CommandAt(double t_s) const;
};

// Whether `seconds` is a positive whole number of control ticks (sim::kControlPeriodS, 0.02 s),
// to 1e-9 s: a push of that duration gets exactly seconds / 0.02 ticks of its force.
bool IsWholeTicks(double seconds);
// What a push duration is expected to be, for error messages: "a whole number of 0.02 s
// control ticks (0.02, 0.04, ...)".
std::string WholeTicksExpected();

// The scenario with every "params" step component replaced by the given step (m, m, rad) and
// no longer marked: what ClosedLoop::Run and agent::RunAgent take. Other segments and keys are
// unchanged.
Scenario ResolveParamsSteps(const Scenario& scenario, double step_x_m, double step_y_m, double step_theta_rad);
// (With the walk parameters' step: tools/loop/walk_params_file.h.)

// Loads and validates a scenario file (the file is read and parsed once); unknown keys, wrong
// types, out-of-range values and command times out of order throw sim::ConfigError naming the
// file and the key, e.g. "s.yaml: commands[0].step_x_m: expected a number in [-0.2, 0.2] m or
// params, got \"0.5\"". Without a `name:` the name is the file's stem.
Scenario LoadScenario(const std::string& path);
// The same from YAML text; `source_name` stands for the file in messages. No name is made up
// and source_path stays empty.
Scenario ParseScenario(const std::string& yaml_text, const std::string& source_name);
// The names of configs/scenarios/*.yaml, sorted; none if the folder cannot be read.
std::vector<std::string> ShippedScenarioNames(const std::string& configs_dir);
// configs/scenarios/<name>.yaml under the data directory; a clear error lists the known names.
std::string ScenarioPath(const std::string& configs_dir, const std::string& name);
// The walk parameter file of a scenario: <configs_dir>/walk_default.yaml without a `params:`
// key; an absolute `params:` path as given; a relative one in the scenario file's folder if it
// exists there, else in configs_dir (where the shipped scenarios keep theirs). Throws
// ConfigError naming the scenario file and every path tried if none exists.
std::string ParamsPath(const Scenario& scenario, const std::string& configs_dir);
// A configuration file named on the command line or in Python (--params, --noise, --config):
// the path as given if anything is there (a directory too, for the reader to refuse), else a
// bare file name (no '/') in configs_dir, with ".yaml" added if it has no extension, as a
// scenario's params: resolves; else the name as given, for the reader's "no such file".
std::string ConfigFilePath(const std::string& configs_dir, const std::string& name);

// (Noise files, naowalk walk --noise: tools/loop/noise_file.h.)

}  // namespace naowalk::loop
