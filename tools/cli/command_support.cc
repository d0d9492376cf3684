// What every naowalk subcommand shares (tools/cli/commands.h): the data directory, configuration
// names, output checks made before any work, the summary's output and the --timing option.
#include <filesystem>

#include "tools/cli/commands.h"
#include "tools/common/atomic_file.h"
#include "tools/common/data_dir.h"
#include "tools/loop/controller_registry.h"
#include "tools/loop/scenario.h"

namespace naowalk::cli {

std::string DataPath(const std::string& relative) { return common::DataDir() + "/" + relative; }

std::string DefaultModelPath(int robot_type) {
  return DataPath("models/nao_type" + std::to_string(robot_type) + ".urdf");
}

std::string ConfigOption(const CommandLine& a, const std::string& option, const std::string& fallback) {
  if (!a.Has(option)) return fallback;
  return loop::ConfigFilePath(DataPath("configs"), a.String(option, ""));
}

void CheckOutputPath(const CommandLine& a, const std::string& option, const std::string& path) {
  if (path.empty() || path == "-") return;
  namespace fs = std::filesystem;
  std::error_code error;
  if (fs::is_directory(path, error)) a.Fail(option, "a file to write", "a directory " + common::QuoteInput(path));
  try {
    common::CheckDirectoryWritable(common::DirectoryOf(path));
  } catch (const std::exception& e) {
    a.Fail(option, "a file in a writable directory", std::string(e.what()));
  }
}

void CheckOutputOptions(const CommandLine& a, std::initializer_list<const char*> options) {
  for (const char* option : options)
    if (a.Declares(option) && a.Has(option)) CheckOutputPath(a, option, a.String(option, ""));
}

void FailOption(const CommandLine& a, const std::string& option, const std::exception& error) {
  const std::string what = error.what();
  const size_t expected = what.find("expected ");
  throw common::UsageError("naowalk " + a.command() + ": --" + option + ": " +
                           (expected == std::string::npos ? what : what.substr(expected)));
}

bool JsonToStdout(const CommandLine& a) { return a.Declares("json") && a.String("json", "") == "-"; }

std::FILE* TextOutput(const CommandLine& a) { return JsonToStdout(a) ? stderr : stdout; }

bool UnderMpiRun() {
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
    if (const char* v = std::getenv(var); v && std::atoi(v) > 1) return true;
  return false;
}

void PrintSummary(const CommandLine& a, const common::Summary& summary) {
  if (!JsonToStdout(a)) std::fputs(summary.ToText().c_str(), stdout);
  if (auto json = a.Declares("json") ? a.OptionalString("json") : std::nullopt) WriteOutput(*json, summary.ToJson());
}

void WriteOutput(const std::string& path, const std::string& text) {
  if (path == "-") {
    std::fputs(text.c_str(), stdout);
    return;
  }
  common::WriteFileAtomically(path, text);
}

std::string ScenarioHelp(const std::string& lead) {
  std::string names;
  try {
    for (const std::string& name : loop::ShippedScenarioNames(DataPath("configs"))) names += name + ", ";
  } catch (const std::exception&) {  // no data directory: the help still prints
  }
  return lead + " " + names + "or a scenario YAML file";
}

void AddControllerOption(CommandLine& c) {
  std::string names;
  for (const std::string& name : loop::ControllerNames()) names += (names.empty() ? "" : ", ") + name;
  c.AddChoice("controller", "NAME", "the controller that walks: " + names + " (default paper, the paper's engine)",
              loop::ControllerNames());
  c.AddText("policy", "P",
            "a learned residual on the paper's engine: a policy file (naowalk-policy-1, e.g. "
            "configs/policies/push_residual.yaml), a path or a name in configs/");
}

std::shared_ptr<const loop::MlpPolicy> PolicyOption(const CommandLine& a) {
  if (!a.Declares("policy") || !a.Has("policy")) return nullptr;
  return std::make_shared<const loop::MlpPolicy>(loop::MlpPolicy::Load(ConfigOption(a, "policy")));
}

std::unique_ptr<loop::Controller> ControllerOption(const CommandLine& a, const sim::RobotModel& model,
                                                   const walk::WalkParams& params) {
  const std::shared_ptr<const loop::MlpPolicy> policy = PolicyOption(a);
  try {
    return loop::MakeController(a.String("controller", "paper"), model, params, policy);
  } catch (const std::invalid_argument& e) {
    if (policy) throw std::runtime_error(std::string("--policy: ") + e.what());
    throw;
  }
}

void AddTimingOption(CommandLine& c) {
  c.AddChoice("timing", "T",
              "simspark (default: SimSpark's agent loop, commands act one cycle "
              "after they are sent) or ideal (not SimSpark: in-world servo, no delay)",
              {"simspark", "ideal"});
}

void ApplyTimingOption(const CommandLine& a, sim::WorldConfig& config) {
  if (!a.Has("timing")) return;
  config.timing = a.String("timing", "") == "simspark" ? sim::Timing::kSimSpark : sim::Timing::kIdeal;
}

}  // namespace naowalk::cli
