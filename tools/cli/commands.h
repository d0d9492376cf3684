// The naowalk subcommands. Each has a function that declares its command line (options, their
// checks and help: tools/common/command_line.h) and one that runs it on the parsed command
// line, returning the exit status; a run throws common::UsageError (exit 2) or another
// std::exception (exit 1) on bad input.
#pragma once

#include <cstdio>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>

#include "sim/world_config.h"
#include "tools/common/command_line.h"
#include "tools/common/summary.h"
#include "tools/loop/controller.h"
#include "tools/loop/mlp_policy.h"
#include "tools/loop/policy_record.h"
#include "walk/walk_params.h"

namespace naowalk::sim {
class YamlWriter;
}

namespace naowalk::cli {

using common::CommandLine;

CommandLine ModelCommandLine();
CommandLine StandCommandLine();
CommandLine WalkCommandLine();
CommandLine PushCommandLine();
CommandLine LqgCommandLine();
CommandLine OptimizeCommandLine();
CommandLine TuneCommandLine();
CommandLine RenderCommandLine();
CommandLine AgentCommandLine();
CommandLine ServeCommandLine();

int RunModel(const CommandLine& args);
int RunStand(const CommandLine& args);
int RunWalk(const CommandLine& args);
int RunPush(const CommandLine& args);
int RunLqg(const CommandLine& args);
int RunOptimize(const CommandLine& args, int argc, char** argv);
// argv is the command for walk.yaml's header.
int RunTune(const CommandLine& args, int argc, char** argv);
int RunRender(const CommandLine& args);
int RunAgent(const CommandLine& args);
int RunServe(const CommandLine& args);

// models/nao_type<N>.urdf inside the data directory naowalk was built from or installed to.
std::string DefaultModelPath(int robot_type);
std::string DataPath(const std::string& relative);
// The configuration file an option names (loop::ConfigFilePath: as given, else a bare name in
// the data directory's configs/), or `fallback` when the option was not given.
std::string ConfigOption(const CommandLine& a, const std::string& option, const std::string& fallback = "");
// The help of --scenario: `lead`, the shipped scenario names, then "or a scenario YAML file".
std::string ScenarioHelp(const std::string& lead);
// Declares --controller NAME (loop::ControllerNames(), default paper).
void AddControllerOption(CommandLine& c);
// The --controller's controller for the model and walk parameters; an unknown name is a
// UsageError naming the option.
// --policy P of AddControllerOption, loaded (null without it); a bad file is a ConfigError.
std::shared_ptr<const loop::MlpPolicy> PolicyOption(const CommandLine& a);
std::unique_ptr<loop::Controller> ControllerOption(const CommandLine& a, const sim::RobotModel& model,
                                                   const walk::WalkParams& params);
// The record of --policy (tools/cli/run_records.cc): the file PolicyOption loads and its
// digest, nullopt without the option. Every record of the run carries it (AddPolicyKeys):
// policy (the path, or "none") and, with a policy, policy_digest.
std::optional<loop::PolicyRecord> PolicyRecordOption(const CommandLine& a);
void AddPolicyKeys(const std::optional<loop::PolicyRecord>& record, common::Summary& summary);
void AddPolicyKeys(const std::optional<loop::PolicyRecord>& record, sim::YamlWriter& writer);
// Declares --timing simspark|ideal, with its help.
void AddTimingOption(CommandLine& c);
// --timing, when given, overrides the world's agent timing (sim::Timing).
void ApplyTimingOption(const CommandLine& a, sim::WorldConfig& config);
// Writes text to a file atomically, or to stdout for "-".
void WriteOutput(const std::string& path, const std::string& text);

// Output checks, made before any work starts, so that a refused path costs no run and leaves
// nothing beside it: `path` ("-" and "" pass) is no directory and its directory is writable,
// else UsageError naming --option.
void CheckOutputPath(const CommandLine& a, const std::string& option, const std::string& path);
// CheckOutputPath for each of `options` the command declares and was given.
// Run by mpirun with more than one rank (OMPI_COMM_WORLD_SIZE, PMI_SIZE or PMIX_SIZE).
bool UnderMpiRun();

void CheckOutputOptions(const CommandLine& a, std::initializer_list<const char*> options);
// --json - : standard output is the JSON alone, so every other line goes to TextOutput().
bool JsonToStdout(const CommandLine& a);
std::FILE* TextOutput(const CommandLine& a);
// A library parser's std::invalid_argument ("render: size: expected ..., got ...") as the
// option's UsageError: "naowalk <command>: --<option>: expected ..., got ...".
[[noreturn]] void FailOption(const CommandLine& a, const std::string& option, const std::exception& error);
// The summary as "key: value" lines on standard output (unless --json -) and as JSON to --json.
void PrintSummary(const CommandLine& a, const common::Summary& summary);

}  // namespace naowalk::cli
