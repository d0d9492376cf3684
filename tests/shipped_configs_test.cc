// Every YAML file naowalk ships (configs/, configs/scenarios/, configs/map/, the optimiser's
// example, the SimSpark comparison's walk parameters) reads back to exactly what it read when
// tests/golden/shipped_configs.txt was recorded: each file's loader result is written out
// canonically (the writers' own YAML, every number as FormatDouble spells it) and hashed. The
// optimiser's checkpoint fingerprint depends on that result, so a change here would also
// refuse to resume a run. A loader also gives what its text parser gives on the file's text.
#include <gtest/gtest.h>

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "sim/format_double.h"
#include "sim/world_config.h"
#include "tools/common/atomic_file.h"
#include "tools/common/fnv1a.h"
#include "tools/loop/mlp_policy.h"
#include "tools/loop/noise_file.h"
#include "tools/loop/scenario.h"
#include "tools/loop/walk_params_file.h"
#include "tools/optimize/optimizer_config.h"
#include "tools/optimize/walk_tuning.h"

namespace naowalk {
namespace {

namespace fs = std::filesystem;

const std::string kSource = NAOWALK_SOURCE_DIR;

// Every field of a scenario, one per line (scenarios have no writer of their own).
std::string ScenarioText(const loop::Scenario& s) {
  std::ostringstream out;
  auto d = [](double v) { return FormatDouble(v); };
  out << "name: " << s.name << "\ndescription: " << s.description << "\nseconds: " << d(s.seconds)
      << "\nparams: " << s.params_file << "\nstart: " << d(s.start_x_m) << " " << d(s.start_y_m) << " "
      << d(s.start_yaw_rad) << "\nbeam_noise: " << d(s.beam_noise_xy_m) << " " << d(s.beam_noise_yaw_rad)
      << "\nobjective: " << static_cast<int>(s.objective.kind) << " " << d(s.objective.direction_rad) << " "
      << d(s.objective.turn_sign) << "\n";
  for (const loop::CommandSegment& c : s.commands)
    out << "command: " << d(c.at_s) << " " << c.walk << " " << d(c.step_x_m) << " " << d(c.step_y_m) << " "
        << d(c.step_theta_rad) << " " << c.x_from_params << c.y_from_params << c.theta_from_params << "\n";
  for (const loop::Push& p : s.pushes)
    out << "push: " << d(p.at_s) << " " << d(p.force_n.x()) << " " << d(p.force_n.y()) << " " << d(p.force_n.z()) << " "
        << d(p.duration_s) << "\n";
  return out.str();
}

// A policy's settings and what it answers to two fixed observations (policies have no writer).
std::string PolicyText(const loop::MlpPolicy& p) {
  std::ostringstream out;
  out << "task: " << p.task() << "\nresidual: " << p.residual()
      << "\nepisode_seconds: " << FormatDouble(p.episode_seconds())
      << "\nstep_scales: " << FormatDouble(p.step_scale_x_m()) << " " << FormatDouble(p.step_scale_y_m()) << " "
      << FormatDouble(p.step_scale_theta_rad()) << "\nresidual_scale_rad: " << FormatDouble(p.residual_scale_rad())
      << "\nresidual_joints:";
  for (const std::string& joint : p.residual_joints()) out << " " << joint;
  for (const auto& [name, value] : p.task_settings()) out << "\n" << name << ": " << FormatDouble(value);
  out << "\nsizes: " << p.observation_size() << " " << p.action_size() << "\n";
  for (const double fill : {0.0, 0.5}) {
    const std::vector<double> observation(p.observation_size(), fill);
    std::vector<double> action(p.action_size());
    loop::MlpWorkspace workspace = p.MakeWorkspace();
    p.Evaluate(observation.data(), action.data(), workspace);
    out << "action at " << FormatDouble(fill) << ":";
    for (const double a : action) out << " " << FormatDouble(a);
    out << "\n";
  }
  return out.str();
}

// What a file's loader reads, written canonically; and what the text parser makes of the
// same text. The reader is chosen by the file's folder and name.
struct ReadBack {
  std::string loaded, parsed;
};

ReadBack Read(const std::string& relative) {
  const std::string path = kSource + "/" + relative;
  const std::string text = common::ReadFile(path);
  const std::string name = fs::path(relative).filename().string();
  const std::string folder = fs::path(relative).parent_path().filename().string();
  if (folder == "scenarios") {
    loop::Scenario parsed = loop::ParseScenario(text, path);
    parsed.source_path = path;  // what LoadScenario adds
    if (parsed.name.empty()) parsed.name = fs::path(path).stem().string();
    return {ScenarioText(loop::LoadScenario(path)), ScenarioText(parsed)};
  }
  if (folder == "policies")
    return {PolicyText(loop::MlpPolicy::Load(path)), PolicyText(loop::MlpPolicy::Parse(text, path))};
  if (name.rfind("walk_", 0) == 0)
    return {loop::WalkParamsToYaml(loop::LoadWalkParams(path)),
            loop::WalkParamsToYaml(loop::ParseWalkParams(text, path))};
  if (name.rfind("noise_", 0) == 0)
    return {loop::NoiseConfigToYaml(loop::LoadNoiseConfig(path)),
            loop::NoiseConfigToYaml(loop::ParseNoiseConfig(text, path))};
  if (name.rfind("world", 0) == 0)
    return {sim::WorldConfigToYaml(sim::LoadWorldConfig(path)),
            sim::WorldConfigToYaml(sim::ParseWorldConfig(text, path))};
  if (name.rfind("ga_", 0) == 0 || name.rfind("cma_", 0) == 0) {
    // The optimiser library's example names the paper's genes, not the walk-tuning problem's.
    const std::vector<std::string> genes =
        name == "ga_example.yaml" ? std::vector<std::string>{} : tuning::GenomeNames();
    return {optimize::ToYaml(optimize::LoadOptimizerConfig(path, genes)),
            optimize::ToYaml(optimize::ParseOptimizerConfig(text, path, genes))};
  }
  ADD_FAILURE() << relative << ": expected a file this test knows a reader for; add one to Read()";
  return {};
}

// The shipped YAML files, relative to the source directory, sorted.
std::vector<std::string> ShippedYamlFiles() {
  std::vector<std::string> files = {"tools/optimize/ga_example.yaml"};
  for (const char* dir : {"configs", "tests/data/simspark"})
    for (const auto& e : fs::recursive_directory_iterator(kSource + "/" + dir))
      if (e.is_regular_file() && e.path().extension() == ".yaml")
        files.push_back(fs::relative(e.path(), kSource).string());
  std::sort(files.begin(), files.end());
  return files;
}

std::string Hex(uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, h);
  return buf;
}

TEST(ShippedConfigs, ReadBackAsRecordedAndLoadEqualsParse) {
  const std::string golden_path = kSource + "/tests/golden/shipped_configs.txt";
  std::map<std::string, std::string> golden;  // file -> hash
  std::ifstream in(golden_path);
  for (std::string file, hash; in >> file >> hash;) golden[file] = hash;
  const std::vector<std::string> files = ShippedYamlFiles();
  ASSERT_GT(files.size(), 40u) << "the shipped configs were not found under " << kSource;
  std::string expected_golden;  // what the golden file should say, printed on a mismatch
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    const ReadBack r = Read(file);
    EXPECT_EQ(r.loaded, r.parsed) << "the loader and the text parser disagree";
    const std::string hash = Hex(common::Fnv1a64(r.loaded));
    expected_golden += file + " " + hash + "\n";
    EXPECT_EQ(golden[file], hash) << "read back differently than recorded; it now reads as:\n" << r.loaded;
  }
  EXPECT_EQ(golden.size(), files.size()) << "tests/golden/shipped_configs.txt lists other files than are shipped";
  if (HasFailure())
    ADD_FAILURE() << "tests/golden/shipped_configs.txt for the files as they now read:\n" << expected_golden;
}

}  // namespace
}  // namespace naowalk
