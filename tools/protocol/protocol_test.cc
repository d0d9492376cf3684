// The protocol library against the real server's bytes: every recorded perception without a
// vision item is read and written back byte for byte; the writer's number format; the agent and
// trainer parsers on the bad-client experiments; the frame codec on a stream cut anywhere.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "tools/protocol/frame.h"
#include "tools/protocol/messages_in.h"
#include "tools/protocol/perception_text.h"

namespace naowalk::protocol {
namespace {

// The S payloads of tests/data/simspark/transcripts/NAME (no message there needed escaping).
std::vector<std::string> ServerMessages(const std::string& name) {
  std::ifstream in(std::string(NAOWALK_SOURCE_DIR) + "/tests/data/simspark/transcripts/" + name);
  std::vector<std::string> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("S ", 0) != 0) continue;
    out.push_back(line.substr(line.find(' ', 2) + 1));
  }
  return out;
}

// A See with a player (the robot's own arms) is beyond PerceptionText.
void ExpectRoundTrip(const std::string& transcript, int robot_type, size_t at_least) {
  const std::vector<std::string> messages = ServerMessages(transcript);
  PerceptionTextParser parser(robot_type);
  PerceptionWriter writer(robot_type);
  PerceptionText p;
  size_t compared = 0, with_frp = 0, with_identity = 0;
  for (size_t i = 0; i < messages.size(); ++i) {
    const std::string& m = messages[i];
    ASSERT_TRUE(parser.Parse(m, &p)) << transcript << " S " << i << ": " << parser.error();
    ASSERT_EQ(writer.Write(p), m) << transcript << " S " << i;
    ++compared;
    with_frp += p.frp[0].present || p.frp[1].present;
    with_identity += p.gs.identity;
  }
  EXPECT_GE(compared, at_least) << transcript;
  EXPECT_GT(with_frp, 0u) << transcript;
  EXPECT_EQ(with_identity, 1u) << transcript << ": GS names unum and team once";
}

TEST(PerceptionText, WritesTheRealServersType0MessagesByteForByte) {
  ExpectRoundTrip("transcript_type0_stock.txt", 0, 253);
  ExpectRoundTrip("transcript_say.txt", 0, 26);  // its S 24 hears the agent's own say
}

TEST(PerceptionText, WritesTheRealServersSeeOfFlagsGoalsLinesAndPoseByteForByte) {
  // The ground-truth scene: a torso See (objects, mypos, myorien) and a head See (objects,
  // mypos, lines) in every message; PerceptionText keeps one See: the messages are compared
  // with the torso's taken out.
  const std::vector<std::string> messages = ServerMessages("transcript_type0_gt.txt");
  PerceptionTextParser parser(0);
  PerceptionWriter writer(0);
  PerceptionText p;
  size_t compared = 0, lines = 0;
  for (size_t i = 0; i < messages.size(); ++i) {
    std::string m = messages[i];
    const size_t torso_see = m.find(")(See ");
    if (torso_see == std::string::npos || m.find("(P ") != std::string::npos) continue;
    const size_t end = m.find(")(HJ (n hj1)", torso_see);
    ASSERT_NE(end, std::string::npos) << "S " << i;
    m.erase(torso_see + 1, end - torso_see);
    ASSERT_TRUE(parser.Parse(m, &p)) << "S " << i << ": " << parser.error();
    ASSERT_EQ(writer.Write(p), m) << "S " << i;
    lines += static_cast<size_t>(p.see.line_count);
    ++compared;
  }
  EXPECT_GE(compared, 450u);  // 492: the others show a player
  EXPECT_GT(lines, 5000u);
}

TEST(PerceptionText, WritesTheRealServersType4MessagesWithToesByteForByte) {
  ExpectRoundTrip("transcript_type4_stock.txt", 4, 20);
  // The toes' FRP sit before their HJ: rf1 before rlj7, lf1 before llj7.
  PerceptionText p;
  p.frp[2].present = p.frp[3].present = true;
  PerceptionWriter writer(4);
  const std::string m(writer.Write(p));
  EXPECT_LT(m.find("(FRP (n rf1)"), m.find("(HJ (n rlj7)"));
  EXPECT_GT(m.find("(FRP (n rf1)"), m.find("(HJ (n rlj6)"));
  EXPECT_LT(m.find("(FRP (n lf1)"), m.find("(HJ (n llj7)"));
}

TEST(PerceptionText, SeeWithThePoseSitsAfterTheHeadAndPrintsTwoDecimals) {
  PerceptionText p;
  p.now_s = 1.005;  // %.2f of the binary value 1.00499999...
  p.see.present = p.see.has_mypos = p.see.has_myorien = true;
  p.see.mypos_m = {-7.64, -0.12, 0.36};
  p.see.myorien_deg = -1e-9;  // the server prints -0.00
  p.gs.identity = true;
  p.gs.unum = 1;
  PerceptionWriter writer(0);
  const std::string m(writer.Write(p));
  EXPECT_EQ(m.rfind("(time (now 1.00))(GS (unum 1) (team left) (sl 0) (sr 0) (t 0.00) (pm BeforeKickOff))", 0), 0u)
      << m;
  EXPECT_NE(m.find("(HJ (n hj2) (ax 0.00))(See (mypos -7.64 -0.12 0.36) (myorien -0.00))(HJ (n raj1)"),
            std::string::npos)
      << m;
  PerceptionTextParser parser(0);
  PerceptionText back;
  ASSERT_TRUE(parser.Parse(m, &back)) << parser.error();
  EXPECT_TRUE(back.see.has_mypos && back.see.has_myorien);
  EXPECT_EQ(back.see.mypos_m.x, -7.64);
}

TEST(PerceptionText, NoAllocationOnceTheBufferHasGrown) {
  PerceptionWriter writer(4);
  PerceptionText p;
  for (auto& f : p.frp) f.present = true;
  p.see.present = p.see.has_mypos = p.see.has_myorien = true;
  const char* first = writer.Write(p).data();
  for (int k = 0; k < 100; ++k) {
    p.now_s += 0.02;
    for (double& h : p.hinge_deg) h = -123.45 - k;
    ASSERT_EQ(writer.Write(p).data(), first) << "the buffer moved: it was reallocated";
  }
}

TEST(Names, TablesPerRobotType) {
  int n = 0;
  const JointName* j = JointsOfType(0, &n);
  EXPECT_EQ(n, 22);
  EXPECT_EQ(j[0].perceptor, "hj1");
  EXPECT_EQ(j[21].effector, "lle6");
  j = JointsOfType(4, &n);
  EXPECT_EQ(n, 24);
  EXPECT_EQ(j[16].perceptor, "rlj7");
  EXPECT_THROW(JointsOfType(5, &n), std::out_of_range);
  EXPECT_EQ(SceneRobotType("rsg/agent/nao/nao_hetero.rsg", "3"), 3);
  EXPECT_EQ(SceneRobotType("rsg/agent/nao/nao.rsg", ""), 0);
  EXPECT_EQ(SceneRobotType("rsg/agent/nao/nao_hetero.rsg", "5"), -1);
  EXPECT_EQ(SceneRobotType("rsg/agent/soccerbot.rsg", ""), -1);
}

// The bad-client experiments of transcript_bad_client.txt, as the real server took them.
TEST(AgentMessages, BadInputAsTheRealServerTakesIt) {
  AgentMessageParser parser(0);
  AgentCommands c;
  // Unclosed: nothing, not even the (syn), acts.
  EXPECT_FALSE(parser.Parse("(he1 0.50000(syn)", &c));
  EXPECT_FALSE(c.syn);
  ASSERT_EQ(parser.problems().size(), 1u);
  EXPECT_NE(parser.problems()[0].find("malformed"), std::string::npos);
  // A stray ")": the lists before it act, what follows (the syn) does not.
  EXPECT_TRUE(parser.Parse("(he1 0.50000))(syn)", &c));
  EXPECT_TRUE(c.velocity_set[0]);
  EXPECT_EQ(c.velocity_radps[0], 0.5);
  EXPECT_FALSE(c.syn);
  EXPECT_TRUE(parser.Parse("(syn)(he1 0.50000))", &c));
  EXPECT_TRUE(c.syn && c.velocity_set[0]);
  // atof: no number reads 0.
  EXPECT_TRUE(parser.Parse("(he1 abc)(syn)", &c));
  EXPECT_TRUE(c.velocity_set[0]);
  EXPECT_EQ(c.velocity_radps[0], 0.0);
  ASSERT_EQ(parser.problems().size(), 1u);
  EXPECT_NE(parser.problems()[0].find("he1: expected one finite number"), std::string::npos);
  // Unknown and other-type effectors are skipped, the rest acts.
  EXPECT_TRUE(parser.Parse("(nosuchjoint 1.00000)(lle7 1)(he2 -1)(syn)", &c));
  EXPECT_TRUE(c.syn && c.velocity_set[1]);
  ASSERT_EQ(parser.problems().size(), 2u);
  EXPECT_NE(parser.problems()[0].find("unknown effector \"(nosuchjoint"), std::string::npos);
  EXPECT_NE(parser.problems()[1].find("the toes lle7, rle7 are type 4's"), std::string::npos);
  // The handshake.
  AgentMessageParser before_scene;
  EXPECT_TRUE(before_scene.Parse("(scene rsg/agent/nao/nao_hetero.rsg 4)", &c));
  EXPECT_TRUE(c.scene);
  EXPECT_EQ(c.scene_path, "rsg/agent/nao/nao_hetero.rsg");
  EXPECT_EQ(c.scene_type, "4");
  EXPECT_TRUE(parser.Parse("(init (unum 7)(teamname FCPortugal))(syn)", &c));
  EXPECT_TRUE(c.init && c.syn);
  EXPECT_EQ(c.unum, 7);
  EXPECT_EQ(c.team, "FCPortugal");
  EXPECT_TRUE(parser.Parse("(beam -10 0.5 30)(say hello)(syn)", &c));
  EXPECT_TRUE(c.beam && c.say && c.syn);
  EXPECT_EQ(c.beam_y_m, 0.5);
}

TEST(TrainerMessages, TheCommandsAgentsAndGymsSend) {
  TrainerMessageParser parser;
  std::vector<TrainerCommand> c;
  ASSERT_TRUE(parser.Parse(
      "(playMode PlayOn)(ball (pos 14.00 9.00 0.0420) (vel 0 0 0))(agent (unum 1) (team Left) (move -10 0 0.35 -90))"
      "(agent (unum 1) (team Left) (pos -9 0 0.5))(kickOff Left)(killsim)",
      &c));
  EXPECT_TRUE(parser.problems().empty());
  ASSERT_EQ(c.size(), 6u);
  EXPECT_EQ(c[0].play_mode, PlayMode::kPlayOn);
  EXPECT_EQ(c[1].kind, TrainerCommand::Kind::kBall);
  EXPECT_TRUE(c[1].has_vel);
  EXPECT_EQ(c[2].kind, TrainerCommand::Kind::kMoveAgent);
  EXPECT_TRUE(c[2].has_rotation);
  EXPECT_EQ(c[2].rotation_deg, -90.0);
  EXPECT_FALSE(c[3].has_rotation);
  EXPECT_EQ(c[4].play_mode, PlayMode::kKickOffLeft);
  EXPECT_EQ(c[5].kind, TrainerCommand::Kind::kKillSim);
  ASSERT_TRUE(parser.Parse("(dropBall)(playMode Nonsense)(agent (unum 1) (fly 1))", &c));
  EXPECT_TRUE(c.empty());
  EXPECT_EQ(parser.problems().size(), 3u);
  EXPECT_FALSE(parser.Parse("(playMode PlayOn", &c));
}

TEST(Frame, DecodesAStreamCutAnywhere) {
  const std::string stream = EncodeFrame("(syn)") + EncodeFrame("(he1 0.5)(syn)");
  for (size_t cut = 0; cut <= stream.size(); ++cut) {
    FrameDecoder d(1 << 16);
    std::vector<std::string> got;
    std::string_view payload;
    d.Feed(stream.data(), cut);
    while (d.Next(&payload) == FrameDecoder::Result::kFrame) got.emplace_back(payload);
    d.Feed(stream.data() + cut, stream.size() - cut);
    while (d.Next(&payload) == FrameDecoder::Result::kFrame) got.emplace_back(payload);
    ASSERT_EQ(got, (std::vector<std::string>{"(syn)", "(he1 0.5)(syn)"})) << "cut at " << cut;
    EXPECT_EQ(d.pending_bytes(), 0u);
  }
  FrameDecoder d(100);
  const unsigned char huge[4] = {0x80, 0, 0, 0};
  d.Feed(reinterpret_cast<const char*>(huge), 4);
  std::string_view payload;
  EXPECT_EQ(d.Next(&payload), FrameDecoder::Result::kOversized);
  EXPECT_EQ(d.oversized_length(), 0x80000000u);
}

}  // namespace
}  // namespace naowalk::protocol
