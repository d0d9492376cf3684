// naowalk: the command-line front end. It picks the subcommand by its first word, parses the
// rest with the subcommand's CommandLine (CLI11) and runs it; the work happens in the libraries.
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "tools/cli/commands.h"
#include "tools/common/data_dir.h"
#include "tools/common/summary.h"

namespace {

using naowalk::cli::CommandLine;

struct Command {
  CommandLine (*declare)();
  int (*run)(const CommandLine&, int argc, char** argv);
};

// In the order "naowalk --help" lists them.
const Command kCommands[] = {
    {naowalk::cli::ModelCommandLine, [](const CommandLine& a, int, char**) { return naowalk::cli::RunModel(a); }},
    {naowalk::cli::StandCommandLine, [](const CommandLine& a, int, char**) { return naowalk::cli::RunStand(a); }},
    {naowalk::cli::WalkCommandLine, [](const CommandLine& a, int, char**) { return naowalk::cli::RunWalk(a); }},
    {naowalk::cli::PushCommandLine, [](const CommandLine& a, int, char**) { return naowalk::cli::RunPush(a); }},
    {naowalk::cli::LqgCommandLine, [](const CommandLine& a, int, char**) { return naowalk::cli::RunLqg(a); }},
    {naowalk::cli::OptimizeCommandLine, naowalk::cli::RunOptimize},
    {naowalk::cli::TuneCommandLine, naowalk::cli::RunTune},
    {naowalk::cli::RenderCommandLine, [](const CommandLine& a, int, char**) { return naowalk::cli::RunRender(a); }},
    {naowalk::cli::AgentCommandLine, [](const CommandLine& a, int, char**) { return naowalk::cli::RunAgent(a); }},
    {naowalk::cli::ServeCommandLine, [](const CommandLine& a, int, char**) { return naowalk::cli::RunServe(a); }},
};

// The data directory, or where it should be, for the usage text (which prints without one).
std::string DataDirForHelp() {
  try {
    return naowalk::common::DataDir();
  } catch (const std::exception&) {
    return "<prefix>/share/naowalk";
  }
}

// The overall usage: every command with its summary, from the commands' own declarations.
std::string Usage() {
  std::string out = "usage: naowalk <command> [options]\ncommands:\n";
  for (const Command& c : kCommands) {
    const CommandLine line = c.declare();
    char name[16];
    std::snprintf(name, sizeof name, "  %-10s", line.command().c_str());
    out += name + line.summary() + "\n";
  }
  return out +
         "\"naowalk <command> --help\" (or -h) prints the options of one command; \"naowalk --version\" the\n"
         "version. Configs, models and docs are in " +
         DataDirForHelp() + ".\n";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace naowalk;
  const bool help =
      argc >= 2 && (!std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "help"));
  if (argc == 2 && !std::strcmp(argv[1], "--version")) {
    std::printf("naowalk %s\n", NAOWALK_VERSION);
    return 0;
  }
  if (argc < 2 || (help && argc == 2)) {
    std::fputs(Usage().c_str(), argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  // "naowalk help walk" is "naowalk walk --help".
  if (help && argc > 3) {
    std::fprintf(stderr, "naowalk %s: expected one command name, got %d words\n", argv[1], argc - 2);
    return 2;
  }
  const std::string name = help ? argv[2] : argv[1];
  const Command* command = nullptr;
  std::string names;
  for (const Command& c : kCommands) {
    CommandLine line = c.declare();
    names += (names.empty() ? "" : ", ") + line.command();
    if (line.command() == name) command = &c;
  }
  if (!command) {
    std::fprintf(stderr, "naowalk: expected a command (%s), got %s\n", names.c_str(), common::QuoteInput(name).c_str());
    return 2;
  }
  CommandLine args = command->declare();
  if (help) {
    std::fputs(args.Help().c_str(), stdout);
    return 0;
  }
  try {
    args.Parse(std::vector<std::string>(argv + 2, argv + argc));
    return command->run(args, argc, argv);
  } catch (const common::HelpRequested&) {
    std::fputs(args.Help().c_str(), stdout);
    return 0;
  } catch (const common::UsageError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "naowalk %s: %s\n", name.c_str(), e.what());
    return 1;
  }
}
