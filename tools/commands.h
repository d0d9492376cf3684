// The naowalk subcommands. Each has a function that declares its command line (options, their
// checks and help: tools/common/command_line.h) and one that runs it on the parsed command
// line, returning the exit status; a run throws common::UsageError (exit 2) or another
// std::exception (exit 1) on bad input.
#pragma once

#include <string>

#include "sim/world_config.h"
#include "tools/common/command_line.h"

namespace naowalk::cli {

using common::CommandLine;

CommandLine ModelCommandLine();
CommandLine StandCommandLine();
CommandLine WalkCommandLine();
CommandLine LqgCommandLine();
CommandLine OptimizeCommandLine();
CommandLine RenderCommandLine();
CommandLine AgentCommandLine();

int RunModel(const CommandLine& args);
int RunStand(const CommandLine& args);
int RunWalk(const CommandLine& args);
int RunLqg(const CommandLine& args);
int RunOptimize(const CommandLine& args, int argc, char** argv);
int RunRender(const CommandLine& args);
int RunAgent(const CommandLine& args);

// models/nao_type<N>.urdf inside the data directory naowalk was built from or installed to.
std::string DefaultModelPath(int robot_type);
std::string DataPath(const std::string& relative);
// Declares --timing simspark|ideal, with its help.
void AddTimingOption(CommandLine& c);
// --timing, when given, overrides the world's agent timing (sim::Timing).
void ApplyTimingOption(const CommandLine& a, sim::WorldConfig& config);
// Writes text to a file atomically, or to stdout for "-".
void WriteOutput(const std::string& path, const std::string& text);

}  // namespace naowalk::cli
