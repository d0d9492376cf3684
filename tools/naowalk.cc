// naowalk: the command-line front end. It parses arguments and dispatches to a subcommand;
// the work happens in the libraries.
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "tools/commands.h"
#include "tools/common/cli_args.h"
#include "tools/common/summary.h"

namespace {

using naowalk::cli::CommandHelp;

const CommandHelp* const kCommands[] = {&naowalk::cli::kModelHelp, &naowalk::cli::kStandHelp,
                                        &naowalk::cli::kWalkHelp,  &naowalk::cli::kLqgHelp,
                                        &naowalk::cli::kOptimizeHelp, &naowalk::cli::kRenderHelp,
                                        &naowalk::cli::kAgentHelp};

const CommandHelp* FindCommand(const std::string& name) {
  for (const CommandHelp* c : kCommands)
    if (name == c->name) return c;
  return nullptr;
}

// The overall usage: every command with its summary.
std::string Usage() {
  std::string out = "usage: naowalk <command> [options]\ncommands:\n";
  for (const CommandHelp* c : kCommands) {
    char name[16];
    std::snprintf(name, sizeof name, "  %-10s", c->name);
    out += name + std::string(c->summary) + "\n";
  }
  return out + "\"naowalk <command> --help\" (or -h) prints the options of one command.\n";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace naowalk;
  const bool help = argc >= 2 && (!std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") ||
                                  !std::strcmp(argv[1], "help"));
  if (argc < 2 || (help && argc == 2)) {
    std::fputs(Usage().c_str(), argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  // "naowalk help walk" is "naowalk walk --help".
  if (help && argc > 3) {
    std::fprintf(stderr, "naowalk %s: expected one command name, got %d words\n", argv[1], argc - 2);
    return 2;
  }
  const std::string command = help ? argv[2] : argv[1];
  const CommandHelp* const known = FindCommand(command);
  if (!known) {
    std::string names;
    for (const CommandHelp* c : kCommands) names += std::string(names.empty() ? "" : ", ") + c->name;
    std::fprintf(stderr, "naowalk: expected a command (%s), got %s\n", names.c_str(),
                 common::QuoteInput(command).c_str());
    return 2;
  }
  if (help) {
    std::fputs(cli::HelpText(*known).c_str(), stdout);
    return 0;
  }
  const cli::Words args(argv + 2, argv + argc);
  try {
    if (command == "model") return cli::RunModel(args);
    if (command == "stand") return cli::RunStand(args);
    if (command == "walk") return cli::RunWalk(args);
    if (command == "lqg") return cli::RunLqg(args);
    if (command == "optimize") return cli::RunOptimize(args, argc, argv);
    if (command == "render") return cli::RunRender(args);
    return cli::RunAgent(args);
  } catch (const common::HelpRequested&) {
    std::fputs(cli::HelpText(*known).c_str(), stdout);
    return 0;
  } catch (const common::UsageError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "naowalk %s: %s\n", command.c_str(), e.what());
    return 1;
  }
}
