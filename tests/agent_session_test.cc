// naowalk agent against a loopback server that replays recorded rcssserver3d sessions: the
// forward scenario played through, every reply checked, and every server fault (not there,
// silent, disconnecting, truncating, malformed, oversized) ending the run with one line; the
// trainer's placing, a relocation, many walks per connection and the ground-truth guard.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "tests/agent_support.h"
#include "tools/agent/agent_run.h"
#include "tools/loop/paper_controller.h"
#include "tools/loop/scenario.h"

namespace naowalk::agent {
namespace {

using testing::Fault;
using testing::LoadRobot;
using testing::LoadTranscript;
using testing::ReplayServer;
using testing::ServerMessages;

const std::string kRoot = NAOWALK_SOURCE_DIR;

// The torso's (mypos X Y Z) and (myorien DEG) in a message of the ground-truth scene, read by
// plain text search (the torso's See is the one with myorien).
struct RecordedPose {
  double x = 0, y = 0, yaw_deg = 0;
};
RecordedPose TorsoPose(const std::string& m) {
  const size_t orien = m.find("(myorien ");
  const size_t pos = m.rfind("(mypos ", orien);
  RecordedPose p;
  EXPECT_EQ(std::sscanf(m.c_str() + pos, "(mypos %lf %lf", &p.x, &p.y), 2);
  EXPECT_EQ(std::sscanf(m.c_str() + orien, "(myorien %lf", &p.yaw_deg), 1);
  return p;
}

struct Session {
  AgentResult result;
  testing::ReplayReport report;
  int rows = 0;
  double first_pelvis_est_x = 0, last_pelvis_est_x = 0;
};

// The forward scenario played against a replay server of `messages` (a transcript's, maybe
// edited).
Session PlayMessages(std::vector<std::string> messages, Fault fault = Fault::kNone, size_t fault_at = 0,
                     double seconds = -1, double timeout_s = 5.0, bool trainer = false) {
  const auto robot = LoadRobot(0);
  const loop::Scenario scenario = loop::LoadScenario(kRoot + "/configs/scenarios/forward.yaml");
  const walk::WalkParams params = loop::LoadWalkParams(kRoot + "/configs/walk_forward.yaml");
  loop::PaperWalkController controller(*robot.model, params);
  ReplayServer server(std::move(messages), robot.joints, 0, fault, fault_at, trainer);
  AgentOptions options;
  options.port = server.port();
  options.trainer = trainer;  // the recorded sessions beamed
  options.monitor_port = server.monitor_port();
  options.seconds = seconds;
  options.timeout_s = timeout_s;
  Session s;
  options.on_tick = [&](const loop::TickView& v) {
    if (s.rows == 0) s.first_pelvis_est_x = v.output.telemetry.pelvis_est.x();
    s.last_pelvis_est_x = v.output.telemetry.pelvis_est.x();
    ++s.rows;
  };
  s.result = RunAgent(*robot.model, robot.joints, loop::ResolveParamsSteps(scenario, params), controller, options);
  s.report = server.Finish();
  return s;
}

Session Play(const std::string& transcript, Fault fault = Fault::kNone, size_t fault_at = 0, double seconds = -1,
             double timeout_s = 5.0, bool trainer = false) {
  return PlayMessages(ServerMessages(LoadTranscript(transcript)), fault, fault_at, seconds, timeout_s, trainer);
}

std::string Problems(const testing::ReplayReport& r) {
  std::string out;
  for (size_t i = 0; i < r.problems.size() && i < 10; ++i) out += r.problems[i] + "\n";
  return out;
}

TEST(AgentSession, PlaysTheForwardScenarioAgainstTheRecordedGroundTruthServer) {
  const auto messages = ServerMessages(LoadTranscript("transcript_type0_gt.txt"));
  ASSERT_EQ(messages.size(), 603u);
  const Session s = Play("transcript_type0_gt.txt");
  EXPECT_EQ(s.result.status, AgentStatus::kOk) << s.result.error;
  EXPECT_TRUE(s.report.problems.empty()) << Problems(s.report);
  // scene, init, beam, 100 settle cycles (2 s), 500 walk cycles (the scenario's 10 s): one reply
  // per perception but the last, which ends the walk.
  EXPECT_EQ(s.report.perceptions_sent, 603u);
  EXPECT_EQ(s.report.replies.size(), 603u);
  EXPECT_EQ(s.result.walk_ticks, 500);
  EXPECT_EQ(s.rows, 500);
  EXPECT_EQ(s.result.messages_received, 603);
  EXPECT_DOUBLE_EQ(s.result.summary.sim_time_s, 10.0);
  // Scored from the server's ground truth: the recorded torso pose from the walk's first
  // perception (S 102) to its last (S 602); the transcript says 6.49 m, -2.81 m, -45 deg.
  ASSERT_TRUE(s.result.ground_truth_from_server);
  const RecordedPose a = TorsoPose(messages[102]), b = TorsoPose(messages[602]);
  EXPECT_NEAR(s.result.summary.distance_x_m, b.x - a.x, 1e-9);
  EXPECT_NEAR(s.result.summary.deviation_y_m, b.y - a.y, 1e-9);
  EXPECT_NEAR(s.result.summary.distance_x_m, 6.49, 0.01);
  EXPECT_NEAR(s.result.summary.heading_change_rad * 180 / M_PI, b.yaw_deg - a.yaw_deg, 1e-6);
  EXPECT_FALSE(s.result.summary.fell);
}

TEST(AgentSession, WithoutMyposTheSummaryComesFromOdometry) {
  // The stock scene: 253 perceptions = handshake, 100 settle cycles, 150 walk cycles (3 s).
  const Session s = Play("transcript_type0_stock.txt", Fault::kNone, 0, 3.0);
  EXPECT_EQ(s.result.status, AgentStatus::kOk) << s.result.error;
  EXPECT_TRUE(s.report.problems.empty()) << Problems(s.report);
  EXPECT_EQ(s.result.walk_ticks, 150);
  EXPECT_FALSE(s.result.ground_truth_from_server);
  // The controller's own estimate of how far its COM went, from its first to its last tick.
  EXPECT_NEAR(s.result.summary.distance_x_m, s.last_pelvis_est_x - s.first_pelvis_est_x, 1e-9);
  EXPECT_NE(s.result.summary.distance_x_m, 0.0);
}

void ExpectFault(const Session& s, AgentStatus status, const std::string& part) {
  EXPECT_EQ(s.result.status, status) << ToString(s.result.status) << ": " << s.result.error;
  EXPECT_TRUE(IsFault(s.result.status));
  EXPECT_NE(s.result.error.find(part), std::string::npos) << s.result.error;
  EXPECT_EQ(s.result.error.find('\n'), std::string::npos) << s.result.error;
  EXPECT_NE(s.result.error.find("127.0.0.1:"), std::string::npos) << s.result.error;
  // Whatever went wrong, every reply the agent did send was valid.
  EXPECT_TRUE(s.report.problems.empty()) << Problems(s.report);
}

TEST(AgentSession, NoServerListening) {
  const auto robot = LoadRobot(0);
  const loop::Scenario scenario = loop::LoadScenario(kRoot + "/configs/scenarios/forward.yaml");
  const walk::WalkParams params = loop::LoadWalkParams(kRoot + "/configs/walk_forward.yaml");
  loop::PaperWalkController controller(*robot.model, params);
  AgentOptions options;
  options.port = testing::UnusedPort();
  const AgentResult r =
      RunAgent(*robot.model, robot.joints, loop::ResolveParamsSteps(scenario, params), controller, options);
  EXPECT_EQ(r.status, AgentStatus::kNotConnected);
  EXPECT_NE(r.error.find("Connection refused"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("127.0.0.1:" + std::to_string(options.port)), std::string::npos) << r.error;
  EXPECT_EQ(r.messages_received, 0);
}

TEST(AgentSession, SilentServerTimesOut) {
  // Perception 150 (in the walk) never comes; the agent gives up after its timeout.
  const Session s = Play("transcript_type0_gt.txt", Fault::kSilent, 150, -1, 0.5);
  ExpectFault(s, AgentStatus::kTimeout, "the server sent nothing for 0.5 s");
  EXPECT_EQ(s.result.messages_received, 150);
  EXPECT_EQ(s.rows, 150 - 103);  // walk ticks answered before the silence (S 103 .. S 149)
  EXPECT_NE(s.result.error.find("message 150"), std::string::npos) << s.result.error;
}

TEST(AgentSession, SilentServerBeforeTheFirstPerception) {
  const Session s = Play("transcript_type0_gt.txt", Fault::kSilent, 0, -1, 0.5);
  ExpectFault(s, AgentStatus::kTimeout, "message 0");
  EXPECT_EQ(s.rows, 0);
}

TEST(AgentSession, ServerDisconnectsMidRun) {
  const Session s = Play("transcript_type0_gt.txt", Fault::kDisconnect, 300);
  ExpectFault(s, AgentStatus::kDisconnected, "the server closed the connection");
  EXPECT_EQ(s.rows, 300 - 103);
  // The summary covers the walk so far, from the server's ground truth.
  EXPECT_TRUE(s.result.ground_truth_from_server);
  EXPECT_GT(s.result.summary.distance_x_m, 0.5);
}

TEST(AgentSession, ServerDisconnectsInsideAMessage) {
  const Session s = Play("transcript_type0_gt.txt", Fault::kTruncated, 200);
  ExpectFault(s, AgentStatus::kDisconnected, "inside a message");
}

TEST(AgentSession, MalformedPerception) {
  const Session s = Play("transcript_type0_gt.txt", Fault::kMalformed, 120);
  ExpectFault(s, AgentStatus::kMalformed, "message 120: expected a perception, got a malformed one");
  EXPECT_EQ(s.rows, 120 - 103);
}

TEST(AgentSession, MalformedDuringTheHandshake) {
  const Session s = Play("transcript_type0_gt.txt", Fault::kMalformed, 1);
  ExpectFault(s, AgentStatus::kMalformed, "message 1");
}

TEST(AgentSession, OversizedLengthPrefix) {
  const Session s = Play("transcript_type0_gt.txt", Fault::kOversized, 50);
  ExpectFault(s, AgentStatus::kOversized, "expected a length prefix of 1..1048576 bytes, got 2147483648");
  EXPECT_EQ(s.rows, 0);  // still settling: no walk tick yet
}

TEST(AgentSession, RejectsAnUnparsableTeamName) {
  const auto robot = LoadRobot(0);
  const loop::Scenario scenario = loop::LoadScenario(kRoot + "/configs/scenarios/forward.yaml");
  const walk::WalkParams params = loop::LoadWalkParams(kRoot + "/configs/walk_forward.yaml");
  loop::PaperWalkController controller(*robot.model, params);
  AgentOptions options;
  options.team = "two words";
  EXPECT_THROW(RunAgent(*robot.model, robot.joints, loop::ResolveParamsSteps(scenario, params), controller, options),
               std::invalid_argument);
}

// As ClosedLoop::Run, before connecting: a "params" step left in the scenario stands for nothing.
TEST(AgentSession, RejectsAScenarioWithUnresolvedParamsSteps) {
  const auto robot = LoadRobot(0);
  const loop::Scenario scenario = loop::LoadScenario(kRoot + "/configs/scenarios/forward.yaml");
  ASSERT_TRUE(scenario.HasParamsSteps());
  const walk::WalkParams params = loop::LoadWalkParams(kRoot + "/configs/walk_forward.yaml");
  loop::PaperWalkController controller(*robot.model, params);
  AgentOptions options;
  options.port = testing::UnusedPort();
  EXPECT_THROW(RunAgent(*robot.model, robot.joints, scenario, controller, options), std::invalid_argument);
}

// The trainer's session: no beam; PlayOn, the ball away and the robot hanging 5 cm above
// naowalk's beam pose before the settle, held there by a move in every settle cycle; then the
// move to the beam pose itself (torso at naowalk's standing height) and two cycles for it to
// show. 64 KiB of monitor state per cycle are read and dropped (38 MiB in all, far beyond any
// socket buffer).
TEST(AgentSession, WithTheTrainerTheRobotIsPlacedAtNaowalksBeamPose) {
  const Session s = Play("transcript_type0_gt.txt", Fault::kNone, 0, 9.0, 5.0, /*trainer=*/true);
  EXPECT_EQ(s.result.status, AgentStatus::kOk) << s.result.error;
  EXPECT_TRUE(s.report.problems.empty()) << Problems(s.report);
  for (const std::string& reply : s.report.replies) EXPECT_EQ(reply.find("(beam"), std::string::npos) << reply;
  ASSERT_EQ(s.report.trainer_commands.size(), 1u + 100 + 1);
  const testing::TrainerCommand& place = s.report.trainer_commands[0];
  EXPECT_EQ(place.before_reply, 3u);  // scene, init, the cycle that names the side, then this
  EXPECT_NE(place.command.find("(playMode PlayOn)"), std::string::npos) << place.command;
  EXPECT_NE(place.command.find("(ball (pos 14.00 9.00 0.0420)"), std::string::npos) << place.command;
  struct Move {
    double x = 0, y = 0, z = 0, deg = 1;
  };
  const auto read_move = [](const std::string& text) {
    Move m;
    const size_t at = text.find("(agent ");
    EXPECT_EQ(
        std::sscanf(text.c_str() + at, "(agent (unum 1) (team Left) (move %lf %lf %lf %lf))", &m.x, &m.y, &m.z, &m.deg),
        4)
        << text;
    return m;
  };
  const Move hang = read_move(place.command);
  for (size_t k = 1; k <= 100; ++k) {  // the settle's 100 cycles, each held in the air
    EXPECT_EQ(s.report.trainer_commands[k].before_reply, 3u + k);
    EXPECT_EQ(s.report.trainer_commands[k].command, s.report.trainer_commands[1].command);
  }
  const Move held = read_move(s.report.trainer_commands[1].command);
  const testing::TrainerCommand& exact = s.report.trainer_commands[101];
  EXPECT_EQ(exact.before_reply, 3u + 1 + 100);
  const Move beam = read_move(exact.command);
  for (const Move& m : {hang, held, beam}) {
    EXPECT_DOUBLE_EQ(m.x, -10.0);
    EXPECT_DOUBLE_EQ(m.y, 0.0);
    EXPECT_DOUBLE_EQ(m.deg, -90.0);  // the torso body faces its +y: heading 0
  }
  EXPECT_GT(beam.z, 0.30);
  EXPECT_LT(beam.z, 0.40);
  EXPECT_NEAR(hang.z - beam.z, 0.05, 1e-4);
  EXPECT_EQ(held.z, hang.z);
  EXPECT_EQ(s.result.walk_ticks, 450);
}

// Perception 300 on has the pose 2.46 m back, as the soccer rules put it: the walk ends there,
// scored up to the perception before, which is what a run cut there scores.
TEST(AgentSession, ARelocationEndsTheWalkBeforeItIsScored) {
  const Session moved = Play("transcript_type0_gt.txt", Fault::kRelocate, 300);
  ExpectFault(moved, AgentStatus::kRelocated, "relocated at t = ");
  EXPECT_NE(moved.result.error.find("jumped 2.4"), std::string::npos) << moved.result.error;
  // Walk perceptions start at S 103: S 300 is the 198th walk perception, so 197 were scored.
  EXPECT_EQ(moved.result.walk_ticks, 300 - 102);
  EXPECT_EQ(moved.rows, 300 - 103);
  const Session cut = Play("transcript_type0_gt.txt", Fault::kNone, 0, (300 - 103) * 0.02);
  EXPECT_EQ(cut.result.status, AgentStatus::kOk) << cut.result.error;
  EXPECT_EQ(moved.result.summary.distance_x_m, cut.result.summary.distance_x_m);
  EXPECT_EQ(moved.result.summary.deviation_y_m, cut.result.summary.deviation_y_m);
  EXPECT_GT(moved.result.summary.distance_x_m, 2.0);
}

struct Walks {
  std::vector<AgentResult> results;
  testing::ReplayReport report;
};

Walks PlayWalks(const std::string& transcript, int walks, bool trainer, bool require_ground_truth = false) {
  const auto robot = LoadRobot(0);
  const loop::Scenario scenario = loop::LoadScenario(kRoot + "/configs/scenarios/forward.yaml");
  const walk::WalkParams params = loop::LoadWalkParams(kRoot + "/configs/walk_forward.yaml");
  loop::PaperWalkController controller(*robot.model, params);
  ReplayServer server(ServerMessages(LoadTranscript(transcript)), robot.joints, 0, Fault::kNone, 0, trainer);
  AgentOptions options;
  options.port = server.port();
  options.trainer = trainer;
  options.monitor_port = server.monitor_port();
  options.seconds = 1.0;
  options.settle_s = 0.4;
  options.require_ground_truth = require_ground_truth;
  Walks w;
  {
    AgentSession session(*robot.model, robot.joints, options);
    for (int k = 0; k < walks; ++k)
      w.results.push_back(session.Run(loop::ResolveParamsSteps(scenario, params), controller));
  }  // disconnects
  w.report = server.Finish();
  return w;
}

// One connection, three walks: one scene and one init, and each walk placed by the trainer.
TEST(AgentSession, ManyWalksOnOneConnection) {
  const Walks w = PlayWalks("transcript_type0_gt.txt", 3, /*trainer=*/true);
  EXPECT_TRUE(w.report.problems.empty()) << Problems(w.report);
  ASSERT_EQ(w.results.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(w.results[k].status, AgentStatus::kOk) << w.results[k].error;
    EXPECT_EQ(w.results[k].walk_index, k);
    EXPECT_EQ(w.results[k].walk_ticks, 50);
  }
  int scenes = 0, inits = 0;
  for (const std::string& reply : w.report.replies) {
    scenes += reply.rfind("(scene", 0) == 0;
    inits += reply.rfind("(init", 0) == 0;
  }
  EXPECT_EQ(scenes, 1);
  EXPECT_EQ(inits, 1);
  EXPECT_EQ(w.report.trainer_commands.size(), 3u * (1 + 20 + 1));  // placing, settle, beam pose
  // Each later walk costs its placing cycle, the 20-cycle settle, 2 cycles to show the move and
  // its 50 walk cycles.
  EXPECT_EQ(w.results[1].messages_received - w.results[0].messages_received, 1 + 20 + 2 + 50);
}

TEST(AgentSession, WithoutTheTrainerALaterWalkIsRefused) {
  const Walks w = PlayWalks("transcript_type0_gt.txt", 2, /*trainer=*/false);
  ASSERT_EQ(w.results.size(), 2u);
  EXPECT_EQ(w.results[0].status, AgentStatus::kOk) << w.results[0].error;
  EXPECT_EQ(w.results[1].status, AgentStatus::kNotPlaced);
  EXPECT_NE(w.results[1].error.find("needs the trainer"), std::string::npos) << w.results[1].error;
  EXPECT_EQ(w.results[1].walk_ticks, 0);
}

// The stock scene sends no pose: --require-ground-truth refuses to walk after the settle.
TEST(AgentSession, RequireGroundTruthRefusesTheStockScene) {
  const Walks stock = PlayWalks("transcript_type0_stock.txt", 1, /*trainer=*/false, /*require=*/true);
  EXPECT_EQ(stock.results[0].status, AgentStatus::kNoGroundTruth);
  EXPECT_NE(stock.results[0].error.find("expected the robot's pose"), std::string::npos) << stock.results[0].error;
  EXPECT_EQ(stock.results[0].walk_ticks, 0);
  const Walks gt = PlayWalks("transcript_type0_gt.txt", 1, /*trainer=*/false, /*require=*/true);
  EXPECT_EQ(gt.results[0].status, AgentStatus::kOk) << gt.results[0].error;
  EXPECT_TRUE(gt.results[0].ground_truth_from_server);
}

// The side is the game state's (team left|right), read by the parser: another team named
// "right" in sight, (P (team right) ...), is no reason to refuse (the old raw text search was),
// and a game state that puts the agent on the right is (issue 33, item 8).
TEST(AgentSession, TheSideIsTheGameStatesNotAnyTextThatLooksLikeIt) {
  std::vector<std::string> messages = ServerMessages(LoadTranscript("transcript_type0_gt.txt"));
  std::string& named = messages[2];
  const size_t player = named.find("(P (team naowalk)");
  ASSERT_NE(player, std::string::npos);
  std::vector<std::string> seen = messages;
  seen[2].replace(player, 17, "(P (team right)");
  const Session played = PlayMessages(seen, Fault::kNone, 0, 1.0, 5.0, /*trainer=*/true);
  EXPECT_EQ(played.result.status, AgentStatus::kOk) << played.result.error;
  EXPECT_TRUE(played.report.problems.empty()) << Problems(played.report);
  ASSERT_FALSE(played.report.trainer_commands.empty());
  EXPECT_NE(played.report.trainer_commands[0].command.find("(team Left)"), std::string::npos);

  named.replace(named.find("(team left)"), 11, "(team right)");
  const Session right = PlayMessages(messages, Fault::kNone, 0, 1.0, 5.0, /*trainer=*/true);
  EXPECT_EQ(right.result.status, AgentStatus::kNotPlaced);
  EXPECT_NE(right.result.error.find("on the right side"), std::string::npos) << right.result.error;
}

// A server takes no pushes from its agents: a scenario with pushes is refused before anything
// is sent, in one line naming the scenario and the backend, instead of a walk that "survived" a
// push it never had (issue 33, item 1).
TEST(AgentSession, RefusesAScenarioWithPushesItCannotGive) {
  const auto robot = LoadRobot(0);
  const loop::Scenario scenario = loop::LoadScenario(kRoot + "/configs/scenarios/push.yaml");
  ASSERT_FALSE(scenario.pushes.empty());
  const walk::WalkParams params = loop::LoadWalkParams(kRoot + "/configs/walk_forward.yaml");
  loop::PaperWalkController controller(*robot.model, params);
  AgentOptions options;
  options.port = 1;  // nobody listens: the refusal comes before any connection
  AgentSession session(*robot.model, robot.joints, options);
  try {
    session.Run(loop::ResolveParamsSteps(scenario, params), controller);
    FAIL() << "a push scenario was played on a server";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("scenario " + scenario.name + ": pushes:"), std::string::npos) << what;
    EXPECT_NE(what.find("the server 127.0.0.1:1"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace naowalk::agent
