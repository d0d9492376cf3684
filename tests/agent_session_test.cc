// naowalk agent against a loopback server that replays recorded rcssserver3d sessions: the
// forward scenario played through, every reply checked, and every server fault (not there,
// silent, disconnecting, truncating, malformed, oversized) ending the run with one line.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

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

Session Play(const std::string& transcript, Fault fault = Fault::kNone, size_t fault_at = 0, double seconds = -1,
             double timeout_s = 5.0) {
  const auto robot = LoadRobot(0);
  const loop::Scenario scenario = loop::LoadScenario(kRoot + "/configs/scenarios/forward.yaml");
  const walk::WalkParams params = loop::LoadWalkParams(kRoot + "/configs/walk_forward.yaml");
  loop::PaperWalkController controller(*robot.model, params);
  ReplayServer server(ServerMessages(LoadTranscript(transcript)), robot.joints, 0, fault, fault_at);
  AgentOptions options;
  options.port = server.port();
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

}  // namespace
}  // namespace naowalk::agent
