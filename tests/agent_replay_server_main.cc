// agent_replay_server TRANSCRIPT ROBOT_TYPE [FAULT AT] [trainer]: serves one naowalk agent on 127.0.0.1
// with the recorded perceptions of tests/data/simspark/transcripts/TRANSCRIPT (see
// agent_support.h). Prints "port N" once listening ("port N monitor M" with a trainer port); exits 0 when an agent
// connected and every reply was valid, 1 otherwise (the problems on stderr), 2 on bad arguments. FAULT: none, silent,
// disconnect, truncated, malformed, oversized, relocate; AT: the perception it replaces (relocate: from which on the
// pose is moved). trainer: listen on a monitor port too.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>

#include "tests/agent_support.h"

int main(int argc, char** argv) {
  using naowalk::agent::testing::Fault;
  bool trainer = false;
  if (argc > 3 && !std::strcmp(argv[argc - 1], "trainer")) {
    trainer = true;
    --argc;
  }
  if (argc != 3 && argc != 5) {
    std::fprintf(stderr, "usage: agent_replay_server TRANSCRIPT ROBOT_TYPE [FAULT AT] [trainer]\n");
    return 2;
  }
  const struct {
    const char* name;
    Fault fault;
  } faults[] = {{"none", Fault::kNone},           {"silent", Fault::kSilent},       {"disconnect", Fault::kDisconnect},
                {"truncated", Fault::kTruncated}, {"malformed", Fault::kMalformed}, {"oversized", Fault::kOversized},
                {"relocate", Fault::kRelocate}};
  Fault fault = Fault::kNone;
  size_t at = 0;
  if (argc == 5) {
    bool known = false;
    for (const auto& f : faults)
      if (!std::strcmp(argv[3], f.name)) fault = f.fault, known = true;
    if (!known) {
      std::fprintf(stderr,
                   "agent_replay_server: FAULT: expected none, silent, disconnect, truncated, malformed, oversized or "
                   "relocate, "
                   "got \"%s\"\n",
                   argv[3]);
      return 2;
    }
    at = std::strtoul(argv[4], nullptr, 10);
  }
  try {
    const int type = std::atoi(argv[2]);
    const auto robot = naowalk::agent::testing::LoadRobot(type);
    naowalk::agent::testing::ReplayServer server(
        naowalk::agent::testing::ServerMessages(naowalk::agent::testing::LoadTranscript(argv[1])), robot.joints, type,
        fault, at, trainer);
    if (trainer)
      std::printf("port %d monitor %d\n", server.port(), server.monitor_port());
    else
      std::printf("port %d\n", server.port());
    std::fflush(stdout);
    const auto report = server.Finish();
    for (const std::string& p : report.problems) std::fprintf(stderr, "agent_replay_server: %s\n", p.c_str());
    std::fprintf(stderr, "agent_replay_server: %zu perceptions sent, %zu replies\n", report.perceptions_sent,
                 report.replies.size());
    return report.accepted && report.problems.empty() ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "agent_replay_server: %s\n", e.what());
    return 2;
  }
}
