// The naowalk subcommands. Each takes the words after its name, returns the exit status and
// throws common::UsageError (exit 2) or another std::exception (exit 1) on bad input.
#pragma once

#include <string>
#include <vector>

#include "sim/world_config.h"
#include "tools/common/cli_args.h"

namespace naowalk::cli {

using Words = std::vector<std::string>;

// The help of one subcommand, kept beside its argument parsing. "naowalk <command> --help"
// (or -h) prints HelpText(); "naowalk --help" lists every command's summary.
struct CommandHelp {
  const char* name;      // "walk"
  const char* synopsis;  // what follows "usage: naowalk walk "
  const char* summary;   // one line: what the command does
  const char* options;   // one or more lines per option, each "  --name VALUE  meaning"
};
extern const CommandHelp kModelHelp, kStandHelp, kWalkHelp, kLqgHelp, kOptimizeHelp, kRenderHelp, kAgentHelp;
// "usage: naowalk <name> <synopsis>", the summary, then "options:" and the options.
std::string HelpText(const CommandHelp& help);

int RunModel(const Words& args);
int RunStand(const Words& args);
int RunWalk(const Words& args);
int RunLqg(const Words& args);
int RunOptimize(const Words& args, int argc, char** argv);
int RunRender(const Words& args);
int RunAgent(const Words& args);

// models/nao_type<N>.urdf inside the data directory naowalk was built from or installed to.
std::string DefaultModelPath(int robot_type);
std::string DataPath(const std::string& relative);
// --timing simspark|ideal, when given, overrides the world's agent timing (sim::Timing).
void ApplyTimingOption(const common::CliArgs& a, sim::WorldConfig& config);
// Writes text to a file atomically, or to stdout for "-".
void WriteOutput(const std::string& path, const std::string& text);

}  // namespace naowalk::cli
