// Fuzz target: the bytes as what comes to naowalk serve from the network: a stream of frames
// (protocol::FrameDecoder) whose payloads are read as agent messages (before the scene, for
// type 0 and for type 4) and as trainer messages, and as a perception of both types, written
// back. Nothing may throw; every problem is one line; an accepted perception written back
// reads back to the same text.
#include <string>
#include <string_view>
#include <vector>

#include "tests/fuzz/fuzz_targets.h"
#include "tools/protocol/frame.h"
#include "tools/protocol/messages_in.h"
#include "tools/protocol/perception_text.h"

namespace naowalk::fuzz {
namespace {

void CheckLines(const std::vector<std::string>& problems, const char* what) {
  for (const std::string& p : problems)
    if (p.empty() || p.find('\n') != std::string::npos)
      OracleFailure(std::string(what) + ": a problem must be one line, got \"" + p + "\"");
}

void ReadPayload(std::string_view payload) {
  static protocol::AgentMessageParser agents[3] = {protocol::AgentMessageParser(-1), protocol::AgentMessageParser(0),
                                                   protocol::AgentMessageParser(4)};
  protocol::AgentCommands commands;
  for (auto& parser : agents) {
    const bool acted = parser.Parse(payload, &commands);
    CheckLines(parser.problems(), "agent message");
    if (!acted && parser.problems().empty()) OracleFailure("agent message: ignored without a problem line");
  }
  static protocol::TrainerMessageParser trainer;
  std::vector<protocol::TrainerCommand> trainer_commands;
  trainer.Parse(payload, &trainer_commands);
  CheckLines(trainer.problems(), "trainer message");
  for (int type : {0, 4}) {
    protocol::PerceptionTextParser parser(type);
    protocol::PerceptionText p, again;
    if (!parser.Parse(payload, &p)) continue;
    protocol::PerceptionWriter writer(type);
    const std::string written(writer.Write(p));
    if (!parser.Parse(written, &again)) OracleFailure("perception text: its own text is refused: " + parser.error());
    protocol::PerceptionWriter writer2(type);
    if (writer2.Write(again) != written) OracleFailure("perception text: written, read and written again differs");
  }
}

}  // namespace

int FuzzServerInput(const uint8_t* data, size_t size) {
  ReadPayload(std::string_view(reinterpret_cast<const char*>(data), size));
  protocol::FrameDecoder frames(1 << 16);
  // The same bytes as a stream, in two pieces.
  frames.Feed(reinterpret_cast<const char*>(data), size / 2);
  std::string_view payload;
  while (frames.Next(&payload) == protocol::FrameDecoder::Result::kFrame) ReadPayload(payload);
  frames.Feed(reinterpret_cast<const char*>(data) + size / 2, size - size / 2);
  while (frames.Next(&payload) == protocol::FrameDecoder::Result::kFrame) ReadPayload(payload);
  return 0;
}

}  // namespace naowalk::fuzz

NAOWALK_FUZZ_ENTRY(FuzzServerInput)
