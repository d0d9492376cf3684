// naowalk: the command-line front end. It parses arguments and dispatches to a subcommand;
// the work happens in the libraries.
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "tools/commands.h"
#include "tools/common/cli_args.h"

namespace {

constexpr const char* kUsage =
    "usage: naowalk <command> [options]\n"
    "commands:\n"
    "  model     [--urdf F | --robot-type N] [--json OUT]      describe a robot model\n"
    "  stand     [--seconds S] [--config F] [--timing T] [--seed N] [--json OUT] [--urdf F | --robot-type N]\n"
    "  walk      --scenario NAME [--params F] [--seconds S] [--seed N] [--noise F] [--config F] [--timing T]\n"
    "            [--log OUT.csv] [--json OUT] [--golden F | --check F [--tolerance T]]\n"
    "            [--video OUT.mp4] [--fps F] [--size WxH] [--camera follow|side|fixed]\n"
    "            [--frame T OUT.png] [--quiet]\n"
    "  lqg       --experiment kalman|tracking [--seed N] [--seconds S] [--csv OUT] [--json OUT]\n"
    "  optimize  --scenario NAME --out DIR [--config ga.yaml] [--generations G] [--population P]\n"
    "            [--threads T] [--seed S] [--params F] [--noise F] [--seconds S] [--resume]\n"
    "            [--timing T] [--mpi] [--quiet]\n"
    "  render    --log RUN.csv (--video OUT.mp4 | --frame T OUT.png) [--fps F] [--size WxH]\n"
    "            [--camera MODE] [--urdf F | --robot-type N] [--quiet]\n"
    "  agent     --scenario NAME [--host 127.0.0.1] [--port 3100] [--team naowalk] [--unum 1]\n"
    "            [--robot-type N] [--params F] [--seconds S] [--settle-s 2] [--timeout-s 5]\n"
    "            [--log OUT.csv] [--json OUT] [--quiet]   play one robot on an rcssserver3d 0.7.x\n"
    "--timing simspark (default: SimSpark's agent loop, commands act one cycle after they are sent)\n"
    "       | ideal (not SimSpark: an in-world servo on the true angle, no delay)\n";

}  // namespace

int main(int argc, char** argv) {
  using namespace naowalk;
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "help")) {
    std::fputs(kUsage, argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  const std::string command = argv[1];
  const cli::Words args(argv + 2, argv + argc);
  try {
    if (command == "model") return cli::RunModel(args);
    if (command == "stand") return cli::RunStand(args);
    if (command == "walk") return cli::RunWalk(args);
    if (command == "lqg") return cli::RunLqg(args);
    if (command == "optimize") return cli::RunOptimize(args, argc, argv);
    if (command == "render") return cli::RunRender(args);
    if (command == "agent") return cli::RunAgent(args);
    std::fprintf(stderr, "naowalk: expected a command (model, stand, walk, lqg, optimize, render, agent), got \"%s\"\n",
                 command.c_str());
    return 2;
  } catch (const common::UsageError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "naowalk %s: %s\n", command.c_str(), e.what());
    return 1;
  }
}
