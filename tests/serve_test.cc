// naowalk serve (tools/server/) on localhost, without a real server: naowalk's own agent walks the
// GA forward walk against it and is compared with the same walk in process; the same messages
// give the same perceptions byte for byte; and every kind of bad network input leaves one log
// line, is ignored or closes the connection as rcssserver3d does, and the next agent is served.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <arpa/inet.h>
#include <cmath>
#include <mutex>
#include <thread>

#include "sim/trajectory_hash.h"
#include "tests/serve_client.h"
#include "tools/agent/agent_run.h"
#include "tools/agent/session_start.h"
#include "tools/loop/closed_loop.h"
#include "tools/loop/paper_controller.h"
#include "tools/loop/scenario.h"
#include "tools/loop/simspark_recording.h"
#include "tools/loop/walk_params_file.h"
#include "tools/protocol/frame.h"
#include "tools/protocol/perception_text.h"
#include "tools/server/server.h"

namespace naowalk::server {
namespace {

const std::string kRoot = NAOWALK_SOURCE_DIR;

// A server on free localhost ports, run on its own thread; its log lines kept.
class Running {
 public:
  explicit Running(PerceptionSettings settings, double agent_timeout_s = 20.0) {
    ServeOptions o;
    o.port = 0;
    o.monitor_port = 0;
    o.models_dir = kRoot + "/models";
    o.perception = settings;
    o.agent_timeout_s = agent_timeout_s;
    o.log = [this](const std::string& line) {
      std::lock_guard<std::mutex> lock(mutex_);
      log_.push_back(line);
    };
    server_ = std::make_unique<Server>(o);
    thread_ = std::thread([this] { served_ = server_->Run(); });
  }
  ~Running() {
    server_->Stop();
    thread_.join();
  }
  int port() const { return server_->port(); }
  int monitor_port() const { return server_->monitor_port(); }
  Server& server() { return *server_; }
  std::vector<std::string> log() {
    std::lock_guard<std::mutex> lock(mutex_);
    return log_;
  }
  // The log lines that contain `text`.
  size_t Count(const std::string& text) {
    size_t n = 0;
    for (const std::string& l : log()) n += l.find(text) != std::string::npos;
    return n;
  }
  int Join() {
    thread_.join();
    thread_ = std::thread([] {});
    return served_;
  }

 private:
  std::unique_ptr<Server> server_;
  std::thread thread_;
  std::mutex mutex_;
  std::vector<std::string> log_;
  int served_ = 0;
};

using testing::RawClient;

constexpr const char* kScene0 = "(scene rsg/agent/nao/nao_hetero.rsg 0)";
constexpr const char* kZeros =
    "(he1 0)(he2 0)(lae1 0)(lae2 0)(lae3 0)(lae4 0)(rae1 0)(rae2 0)(rae3 0)(rae4 0)(lle1 0)(lle2 0)(lle3 0)"
    "(lle4 0)(lle5 0)(lle6 0)(rle1 0)(rle2 0)(rle3 0)(rle4 0)(rle5 0)(rle6 0)(syn)";

// scene, init, beam: three perceptions, the agent then in play.
void Handshake(RawClient& c, std::vector<std::string>* got = nullptr) {
  c.Send(kScene0);
  std::string m = c.Receive();
  ASSERT_EQ(m.rfind("(time (now 0.00))(GS (sl 0) (sr 0) (t 0.00) (pm BeforeKickOff))(GYR (n torso)", 0), 0u) << m;
  if (got) got->push_back(m);
  c.Send("(init (unum 1)(teamname naowalk))(syn)");
  m = c.Receive();
  ASSERT_NE(m.find("(HJ (n llj6)"), std::string::npos) << m;
  if (got) got->push_back(m);
  c.Send("(beam -10 0 0)(syn)");
  m = c.Receive();
  ASSERT_NE(m.find("(GS (unum 1) (team left) (sl 0)"), std::string::npos) << "the perception after init's cycle: " << m;
  if (got) got->push_back(m);
}

// The server closes `c` within 3 s.
void ExpectClosed(RawClient& c) {
  bool closed = false;
  c.Receive(3000, &closed);
  EXPECT_TRUE(closed);
}

// The server named what came once in its log and serves the next agent.
void ExpectOneLineAndTheNextAgentServed(Running& server, const std::string& line) {
  EXPECT_EQ(server.Count(line), 1u) << line;
  RawClient next(server.port());
  Handshake(next);
}

// --- naowalk agent against naowalk serve, and the same walk in process ----------------------

struct Walk {
  double distance_x_m = 0.0;
  bool fell = false;
  uint64_t hash = 0;                  // the summary's: the agent's over its perceptions, in process the world's
  uint64_t world_hash = 0;            // the world's trajectory hash since the last beam or move
  std::vector<double> first_angles;   // the walk's first perception, model order
  std::vector<uint64_t> perceptions;  // per tick, a hash of every sensor reading the controller got
};

// Every field of a perception that an agent gets, bit for bit but the sign of a zero (the
// world's CoP of -0.001 m is -0, the agent's +0 once the centre's 0 is added back).
uint64_t HashSensors(const sim::SensorReadings& s) {
  const auto fold = [](uint64_t h, double v) { return sim::HashBits(h, v + 0.0); };
  uint64_t h = fold(sim::kTrajectoryHashSeed, s.time_s);
  for (double q : s.joint_angle_rad) h = fold(h, q);
  for (double r : s.joint_rate_radps) h = fold(h, r);
  for (int k = 0; k < 3; ++k) h = fold(fold(h, s.gyro_T[k]), s.accel_T[k]);
  for (const sim::FootSensor& f : s.feet) {
    h = fold(h, f.in_contact ? 1.0 : 0.0);
    for (int k = 0; k < 3; ++k) h = fold(fold(h, f.force_F[k]), f.cop_F[k]);
  }
  return h;
}

struct WalkSetup {
  explicit WalkSetup(const std::string& params_file = "walk_forward_ga.yaml",
                     const std::string& scenario_name = "forward")
      : params(loop::LoadWalkParams(kRoot + "/configs/" + params_file)),
        model(std::make_shared<const sim::RobotModel>(
            sim::LoadRobotModel(kRoot + "/models/nao_type" + std::to_string(params.robot_type) + ".urdf"))),
        scenario(loop::ResolveParamsSteps(loop::LoadScenario(kRoot + "/configs/scenarios/" + scenario_name + ".yaml"),
                                          params)) {}
  walk::WalkParams params;
  std::shared_ptr<const sim::RobotModel> model;
  loop::Scenario scenario;
};

// The world with joint-angle noise of `noise_rad` (0: none), seeded: slightly perturbed runs.
sim::WorldConfig NoisyWorld(double noise_rad) {
  sim::WorldConfig c;
  c.sensors.noise.joint_angle_rad = noise_rad;
  return c;
}

// In process, from naowalk's beam or (agent_start) as naowalk agent starts on naowalk serve.
Walk InProcess(const WalkSetup& setup, double noise_rad, uint64_t seed, bool agent_start = false) {
  loop::PaperWalkController controller(*setup.model, setup.params);
  loop::ClosedLoop closed_loop = agent_start ? loop::ClosedLoop(setup.model, std::make_unique<agent::AgentStartBackend>(
                                                                                 setup.model, NoisyWorld(noise_rad)))
                                             : loop::ClosedLoop(setup.model, NoisyWorld(noise_rad));
  loop::RunOptions options;
  options.seed = seed;
  Walk w;
  options.on_tick = [&](const loop::TickView& v) {
    if (w.first_angles.empty()) w.first_angles = v.sensors.joint_angle_rad;
    w.perceptions.push_back(HashSensors(v.sensors));
  };
  const loop::RunSummary s = closed_loop.Run(setup.scenario, controller, options);
  w.distance_x_m = s.distance_x_m;
  w.fell = s.fell;
  w.hash = w.world_hash = s.trajectory_hash;
  return w;
}

// naowalk agent (the trainer places the robot) against naowalk serve with the reference
// settings (mypos/myorien every cycle): the summary from the server's pose.
Walk Served(const WalkSetup& setup, double noise_rad, uint64_t seed, agent::AgentResult* result = nullptr) {
  ServeOptions o;
  o.port = o.monitor_port = 0;
  o.models_dir = kRoot + "/models";
  o.perception = ReferenceSettings();
  o.world = NoisyWorld(noise_rad);
  o.seed = seed;
  o.log = [](const std::string&) {};
  Server server(o);
  std::thread thread([&] { server.Run(); });
  loop::PaperWalkController controller(*setup.model, setup.params);
  const std::string map = kRoot + "/models/nao_joint_map.csv";
  agent::AgentOptions options;
  options.port = server.port();
  options.monitor_port = server.monitor_port();
  Walk w;
  options.robot_type = setup.params.robot_type;
  options.on_tick = [&](const loop::TickView& v) {
    if (w.first_angles.empty()) w.first_angles = v.sensors.joint_angle_rad;
    w.perceptions.push_back(HashSensors(v.sensors));
  };
  const agent::AgentResult r = agent::RunAgent(
      *setup.model, agent::MapJoints(*setup.model, loop::LoadJointMap(map), map), setup.scenario, controller, options);
  server.Stop();
  thread.join();
  w.world_hash = server.last_trajectory_hash();
  EXPECT_EQ(r.status, agent::AgentStatus::kOk) << r.error;
  EXPECT_TRUE(r.ground_truth_from_server);
  EXPECT_EQ(r.walk_ticks, 500);
  w.distance_x_m = r.summary.distance_x_m;
  w.fell = r.summary.fell;
  w.hash = r.summary.trajectory_hash;
  if (result) *result = r;
  return w;
}

// naowalk agent against naowalk serve walks what naowalk walks in process from the agent's start
// (agent::AgentStartBackend, `naowalk walk --start agent`), bit for bit: every perception the
// controller gets, and the world's trajectory hash, which the server logs. The two ends differ
// in everything between: the perception's text and its parse, the effectors' text, the
// trainer's moves, the sockets. A forward walk, a walk of the speed map placed by the trainer
// at another heading, and type 4 with its toes.
TEST(Serve, NaowalkAgentWalksExactlyWhatNaowalkWalksInProcessFromTheAgentsStart) {
  const std::pair<const char*, const char*> walks[] = {{"walk_forward_ga.yaml", "forward"},
                                                       {"walk_map_forward_left.yaml", "map-forward-left"},
                                                       {"walk_forward_type4.yaml", "forward"}};
  for (const auto& [params, scenario] : walks) {
    SCOPED_TRACE(std::string(params) + ", scenario " + scenario);
    const WalkSetup setup(params, scenario);
    const Walk served = Served(setup, 0.0, 1);
    const Walk in_process = InProcess(setup, 0.0, 1, /*agent_start=*/true);
    ASSERT_EQ(served.perceptions.size(), in_process.perceptions.size());
    size_t first_difference = 0;
    while (first_difference < served.perceptions.size() &&
           served.perceptions[first_difference] == in_process.perceptions[first_difference])
      ++first_difference;
    EXPECT_EQ(first_difference, served.perceptions.size()) << "the perceptions part at tick " << first_difference;
    EXPECT_EQ(served.world_hash, in_process.world_hash);
    EXPECT_FALSE(served.fell);
    std::printf("naowalk serve: %s %s: world trajectory hash %016llx served, %016llx in process (--start agent)\n",
                params, scenario, static_cast<unsigned long long>(served.world_hash),
                static_cast<unsigned long long>(in_process.world_hash));
  }
}

// From naowalk's own start (the beam) the walks part at the placing (docs/agent.md, "naowalk
// serve"): the protocol cannot set joint angles, so the served walk starts with the joints where
// the agent's settle left them (on SimSpark's 0.01 degree grid of the initial pose), one physics
// step after the trainer's move, as on the real server. The trajectories are then equal to the
// 0.01 degree of the first perception, not bit for bit, and the walk amplifies that: 0.1 mm of
// beam noise moves the GA forward walk's distance by 0.1 m (sd). So distance is compared as the
// mean of an ensemble of slightly perturbed runs (joint-angle noise of 1e-5 rad flips a 0.01
// degree rounding now and then), each run from its own seed, at both ends.
constexpr int kEnsemble = 8;
constexpr double kNoiseRad = 1e-5;
constexpr double kFirstAngleToleranceRad = 0.0001 * M_PI / 180 + 0.01 * M_PI / 180;  // one grid step
constexpr double kPoseResolutionM = 0.01;  // the server's mypos has 2 decimals (m)

TEST(Serve, NaowalkAgentWalksTheGaForwardWalkAsInProcess) {
  const WalkSetup setup;
  agent::AgentResult first;
  const Walk served = Served(setup, 0.0, 0, &first);
  const Walk in_process = InProcess(setup, 0.0, 1);
  EXPECT_FALSE(served.fell);
  EXPECT_FALSE(in_process.fell);
  ASSERT_EQ(served.first_angles.size(), in_process.first_angles.size());
  double worst = 0.0;
  for (size_t i = 0; i < served.first_angles.size(); ++i)
    worst = std::max(worst, std::abs(served.first_angles[i] - in_process.first_angles[i]));
  std::printf(
      "naowalk serve: noise-free: distance_x %.4f m (agent, from the server's mypos) vs %.4f m in process; "
      "the walk's first perception's joint angles differ by up to %.4f deg; hashes %016llx (agent) and "
      "%016llx (in process)\n",
      served.distance_x_m, in_process.distance_x_m, worst * 180 / M_PI, static_cast<unsigned long long>(served.hash),
      static_cast<unsigned long long>(in_process.hash));
  EXPECT_LE(worst, kFirstAngleToleranceRad);

  double sum[2] = {0, 0}, sum2[2] = {0, 0};
  for (int k = 0; k < kEnsemble; ++k) {
    const Walk w[2] = {Served(setup, kNoiseRad, 100 + k), InProcess(setup, kNoiseRad, 100 + k)};
    for (int e = 0; e < 2; ++e) {
      EXPECT_FALSE(w[e].fell) << (e ? "in process" : "served") << ", seed " << 100 + k;
      sum[e] += w[e].distance_x_m;
      sum2[e] += w[e].distance_x_m * w[e].distance_x_m;
    }
  }
  double mean[2], sd[2];
  for (int e = 0; e < 2; ++e) {
    mean[e] = sum[e] / kEnsemble;
    sd[e] = std::sqrt(std::max(0.0, sum2[e] / kEnsemble - mean[e] * mean[e]) * kEnsemble / (kEnsemble - 1));
  }
  std::printf("naowalk serve: %d perturbed runs each: distance_x %.3f +- %.3f m served, %.3f +- %.3f m in process\n",
              kEnsemble, mean[0], sd[0], mean[1], sd[1]);
  // Three standard errors of the difference of the means, plus the pose's resolution.
  const double tolerance = 3.0 * std::sqrt((sd[0] * sd[0] + sd[1] * sd[1]) / kEnsemble) + kPoseResolutionM;
  EXPECT_NEAR(mean[0], mean[1], tolerance);
}

// The agent's hash covers every walk perception's bytes but the clock: two fresh servers, the
// same agent, the same walk to the last bit.
TEST(Serve, NaowalkAgentRepeatsItsWalkOnAFreshServer) {
  const WalkSetup setup;
  const Walk a = Served(setup, 0.0, 0), b = Served(setup, 0.0, 0);
  EXPECT_EQ(a.hash, b.hash);
  EXPECT_EQ(a.distance_x_m, b.distance_x_m);
}

TEST(Serve, TheSameAgentMessagesGiveTheSamePerceptionsByteForByte) {
  std::vector<std::string> runs[2];
  for (auto& got : runs) {
    Running server(StockSettings());
    RawClient c(server.port());
    Handshake(c, &got);
    for (int k = 0; k < 60; ++k) {
      c.Send(k % 7 == 0 ? "(lle4 -1.5)(rle4 -1.5)(he1 0.3)(syn)" : kZeros);
      got.push_back(c.Receive());
      ASSERT_FALSE(got.back().empty()) << "cycle " << k;
    }
  }
  ASSERT_EQ(runs[0].size(), runs[1].size());
  for (size_t i = 0; i < runs[0].size(); ++i) ASSERT_EQ(runs[0][i], runs[1][i]) << "perception " << i;
  // Stock vision: a See every third perception (S 0, 3, 6, ...), beam noise on.
  EXPECT_NE(runs[0][0].find("(See "), std::string::npos);
  EXPECT_EQ(runs[0][1].find("(See"), std::string::npos);
  EXPECT_NE(runs[0][3].find("(See (G2R (pol "), std::string::npos) << runs[0][3];
  EXPECT_EQ(runs[0][3].find("(mypos"), std::string::npos) << "stock: no pose";
  // The effector acts one cycle later: he1 sent after S 2 moves hj1 first in S 4.
  EXPECT_NE(runs[0][3].find("(HJ (n hj1) (ax 0.00))"), std::string::npos) << runs[0][3];
  EXPECT_EQ(runs[0][4].find("(HJ (n hj1) (ax 0.00))"), std::string::npos) << runs[0][4];
}

// The real server's head See after (beam -10 0 0) (transcript_type0_gt.txt S 20, vision noise
// on; its players left out) and naowalk serve's after the same beam: every flag, goal post, the
// ball at the centre spot and every line that one sees, the other sees, in the same order,
// within the recorded noise and the two robots' stance.
TEST(Serve, TheHeadCameraSeesTheFieldAsTheRealServerRecorded) {
  const std::string recorded =
      "(See (G2R (pol 25.03 -2.09 0.50)) (G1R (pol 25.02 2.39 0.58)) (F1R (pol 26.91 21.77 -1.17)) (F2R (pol 26.97 "
      "-22.04 -1.20)) (B (pol 10.02 0.06 -2.74)) (mypos -10.00 0.00 0.54) (L (pol 14.15 -45.17 -2.41) (pol 14.16 44.84 "
      "-1.87)) (L (pol 26.91 "
      "-21.83 -1.10) (pol 26.93 21.77 -1.03)) (L (pol 26.95 21.69 -1.02) (pol 11.57 59.80 -2.67)) (L (pol 26.93 -21.87 "
      "-1.19) (pol 11.56 -60.14 -2.74)) (L (pol 23.42 7.36 -1.04) (pol 23.39 -7.60 -1.38)) (L (pol 23.40 7.64 -1.44) "
      "(pol 25.18 7.01 -1.18)) (L (pol 23.40 -7.21 -1.58) (pol 25.22 -6.76 -1.31)) (L (pol 12.02 -0.08 -2.52) (pol "
      "11.68 5.72 -2.71)) (L (pol 11.67 5.94 -2.60) (pol 10.81 10.22 -2.75)) (L (pol 10.80 10.17 -2.74) (pol 9.59 "
      "11.35 -3.28)) (L (pol 9.57 11.41 -3.41) (pol 8.48 7.84 -3.23)) (L (pol 8.46 8.02 -3.51) (pol 8.00 0.08 -3.84)) "
      "(L (pol 8.02 0.07 -3.72) (pol 8.48 -8.06 -3.71)) (L (pol 8.49 -8.00 -3.84) (pol 9.57 -11.47 -3.28)) (L (pol "
      "9.58 "
      "-11.55 -3.30) (pol 10.81 -10.32 -2.85)) (L (pol 10.79 -10.05 -2.66) (pol 11.68 -5.78 -2.68)) (L (pol 11.72 "
      "-5.86 "
      "-2.50) (pol 12.02 0.10 -2.51)))";
  PerceptionSettings settings = ReferenceSettings();
  settings.sense_myorien = false;  // the recorded head camera sent mypos alone
  Running server(settings);
  RawClient c(server.port());
  Handshake(c);
  std::string m;
  for (int k = 0; k < 17; ++k) {
    c.Send("(syn)");
    m = c.Receive();
  }
  const size_t begin = m.find("(See "), end = m.find(")(HJ (n raj1)");
  ASSERT_NE(begin, std::string::npos) << m;
  const std::string mine = m.substr(begin, end + 1 - begin);
  // Both as a perception with only hj1/hj2, to read them with the protocol's parser.
  // The names point into the text, which must outlive them.
  auto read = [](const std::string& see, std::string* text) {
    protocol::PerceptionText p;
    protocol::PerceptionTextParser parser(0);
    *text = "(time (now 0.00))(GYR (n torso) (rt 0 0 0))(ACC (n torso) (a 0 0 0))" + see;
    int n = 0;
    const protocol::JointName* joints = protocol::JointsOfType(0, &n);
    for (int j = 0; j < n; ++j) *text += "(HJ (n " + std::string(joints[j].perceptor) + ") (ax 0))";
    EXPECT_TRUE(parser.Parse(*text, &p)) << parser.error();
    return p.see;
  };
  std::string text_a, text_b;
  const protocol::SeeText a = read(recorded, &text_a), b = read(mine, &text_b);
  ASSERT_EQ(a.object_count, b.object_count) << mine;
  ASSERT_EQ(a.line_count, b.line_count) << mine;
  // Vision noise (0.15 deg sd and 0.1 % of the distance), the real robot's settling and a beam
  // 0.4 m high there against 0.5 mm here: the head's tilt differs by up to half a degree.
  constexpr double kAngleDeg = 0.5, kDistanceM = 0.1;
  auto near = [&](const protocol::Polar& p, const protocol::Polar& q, const std::string& what) {
    EXPECT_NEAR(p.distance_m, q.distance_m, kDistanceM) << what;
    EXPECT_NEAR(p.horizontal_deg, q.horizontal_deg, kAngleDeg) << what;
    EXPECT_NEAR(p.vertical_deg, q.vertical_deg, kAngleDeg) << what;
  };
  for (int i = 0; i < a.object_count; ++i) {
    EXPECT_EQ(a.objects[i].name, b.objects[i].name);
    near(a.objects[i].pol, b.objects[i].pol, std::string(a.objects[i].name));
  }
  for (int i = 0; i < a.line_count; ++i) {
    near(a.lines[i].a, b.lines[i].a, "line " + std::to_string(i) + " a");
    near(a.lines[i].b, b.lines[i].b, "line " + std::to_string(i) + " b");
  }
}

// --- bad input ----------------------------------------------------------------------------

TEST(Serve, UnknownSceneClosesWithOneLineAndTheNextAgentIsServed) {
  Running server(StockSettings());
  {
    RawClient c(server.port());
    c.Send("(scene rsg/agent/soccerbot058/soccerbot.rsg)");
    bool closed = false;
    EXPECT_EQ(c.Receive(3000, &closed), "");
    EXPECT_TRUE(closed);
  }
  ExpectOneLineAndTheNextAgentServed(server, "expected the scene rsg/agent/nao/nao_hetero.rsg 0..4");
}

TEST(Serve, UnknownEffectorsAndOtherTypesJointsAreIgnoredTheRestActs) {
  Running server(StockSettings());
  RawClient c(server.port());
  Handshake(c);
  c.Send("(nosuchjoint 1.0)(lle7 1)(he1 abc)(he2 1)(say hi)(syn)");
  EXPECT_FALSE(c.Receive().empty());
  EXPECT_EQ(server.Count("unknown effector \"(nosuchjoint"), 1u);
  EXPECT_EQ(server.Count("the toes lle7, rle7 are type 4's"), 1u);
  EXPECT_EQ(server.Count("he1: expected one finite number"), 1u);
  c.Send(kZeros);
  const std::string m = c.Receive();
  EXPECT_EQ(m.find("(HJ (n hj2) (ax 0.00))"), std::string::npos) << "he2 acted: " << m;
}

TEST(Serve, MalformedMessagesAreTreatedAsTheRealServerDoes) {
  Running server(StockSettings());
  RawClient c(server.port());
  Handshake(c);
  for (int k = 0; k < 3; ++k) {  // past the first 5 cycles, where any message runs one
    c.Send(kZeros);
    c.Receive();
  }
  c.Send("(he1 0.50000(syn)");  // unclosed: dropped whole, its (syn) too: no cycle
  EXPECT_EQ(c.Receive(300), "");
  EXPECT_EQ(server.Count("ignored whole"), 1u);
  c.Send("(he1 0.50000))(syn)");  // a stray ")": he1 acts, the (syn) after it does not
  EXPECT_EQ(c.Receive(300), "");
  c.Send("(syn)");
  EXPECT_FALSE(c.Receive().empty());
  EXPECT_EQ(server.Count("acting on the"), 1u);
}

TEST(Serve, OversizedAndTruncatedFramesCloseTheConnectionOnly) {
  Running server(StockSettings());
  {
    RawClient c(server.port());
    Handshake(c);
    c.SendRaw(std::string("\x80\x00\x00\x00", 4));
    ExpectClosed(c);
  }
  EXPECT_EQ(server.Count("expected a length prefix of 1..65536 bytes, got 2147483648"), 1u);
  {
    RawClient c(server.port());
    Handshake(c);
    c.SendRaw(protocol::EncodeFrame(kZeros).substr(0, 20));
    c.Close();
  }
  for (int k = 0; k < 100 && server.Count("inside a message") == 0; ++k) usleep(20000);
  ExpectOneLineAndTheNextAgentServed(server,
                                     "closed the connection inside a message (20 bytes of an unfinished frame)");
}

TEST(Serve, ASecondAgentGetsOneLineAndIsClosed) {
  Running server(StockSettings());
  RawClient first(server.port());
  Handshake(first);
  RawClient second(server.port());
  const std::string line = second.Receive();
  EXPECT_NE(line.find("one agent per process"), std::string::npos) << line;
  ExpectClosed(second);
  first.Send(kZeros);
  EXPECT_FALSE(first.Receive().empty()) << "the first agent plays on";
}

TEST(Serve, TrainerMovesTheRobotAndKillsimEndsTheServer) {
  // The trainer's commands come on the monitor port while the agent plays.
  Running server(ReferenceSettings());
  RawClient c(server.port());
  Handshake(c);
  RawClient trainer(server.monitor_port());
  trainer.Send("(playMode PlayOn)(ball (pos 14 9 0.042) (vel 0 0 0))(agent (unum 1) (team Left) (move -3 2 0.5 -90))");
  usleep(50000);
  c.Send(kZeros);
  const std::string before = c.Receive();  // built before the move
  c.Send(kZeros);
  const std::string after = c.Receive();  // the move, then one step
  EXPECT_NE(before.find("(pm BeforeKickOff)"), std::string::npos) << before;
  EXPECT_NE(after.find("(pm PlayOn)"), std::string::npos) << after;
  EXPECT_NE(after.find("(mypos -3."), std::string::npos) << after;
  EXPECT_EQ(before.find("(mypos -3."), std::string::npos) << before;
  EXPECT_NE(trainer.Receive(), "") << "the per-cycle monitor state";
  trainer.Send("(dropBall)");
  trainer.Send("(killsim)");
  c.Send(kZeros);
  c.Receive();
  EXPECT_EQ(server.Join(), 1);
  EXPECT_EQ(server.Count("unknown trainer command \"(dropBall)\""), 1u);
}

// The ball in naowalk serve's world: seen by the head camera in the See (B, after the flags, as
// the real server lists it), moved by the trainer's (ball ...) after the cycle's step like the
// agent's moves, and reported in the monitor frame.
TEST(Serve, TheBallIsSeenAndTheTrainerMovesIt) {
  Running server(ReferenceSettings());
  RawClient c(server.port());
  Handshake(c);  // beamed to (-10, 0), facing +x; the ball at rest at the centre spot
  RawClient trainer(server.monitor_port());
  auto cycle = [&] {
    c.Send(kZeros);
    return c.Receive();
  };
  for (int k = 0; k < 3; ++k) cycle();  // the beam lands
  // The ball 1 m ahead of the robot, 0.5 m to its left, in PlayOn (in BeforeKickOff the server
  // holds it at the centre spot: below).
  trainer.Send("(playMode PlayOn)(ball (pos -9 0.5 0.042) (vel 0 0 0))");
  usleep(50000);
  const std::string before = cycle();  // built before the ball's move
  std::string after = cycle();         // the move, then one step
  // Reads the See's B (distance m, azimuth and elevation deg) and the head's mypos.
  auto seen_ball = [](const std::string& m, protocol::Polar* b, protocol::Vec3* head) {
    protocol::PerceptionTextParser parser(0);
    protocol::PerceptionText p;
    if (!parser.Parse(m, &p)) return false;
    *head = p.see.mypos_m;
    for (int i = 0; i < p.see.object_count; ++i)
      if (p.see.objects[static_cast<size_t>(i)].name == "B") {
        *b = p.see.objects[static_cast<size_t>(i)].pol;
        return true;
      }
    return false;
  };
  protocol::Polar b_before, b_after;
  protocol::Vec3 head;
  ASSERT_TRUE(seen_ball(before, &b_before, &head)) << before;
  EXPECT_NEAR(b_before.distance_m, 10.0, 0.1) << "still at the centre spot: " << before;
  ASSERT_TRUE(seen_ball(after, &b_after, &head)) << after;
  // From the head camera: the distance and angles of (-9, 0.5, ~0.04) from mypos, within the
  // 2-decimal rounding, the head's tilt and the ball's 1.7 mm settling into the ground.
  const Eigen::Vector3d d(-9.0 - head.x, 0.5 - head.y, 0.042 - head.z);
  std::printf(
      "naowalk serve: the ball at the centre spot seen at (pol %.2f %.2f %.2f), moved to (-9, 0.5) at (pol "
      "%.2f %.2f %.2f); from mypos (%.2f, %.2f, %.2f): %.3f m at %.2f deg, %.2f deg\n",
      b_before.distance_m, b_before.horizontal_deg, b_before.vertical_deg, b_after.distance_m, b_after.horizontal_deg,
      b_after.vertical_deg, head.x, head.y, head.z, d.norm(), std::atan2(d.y(), d.x()) * 180 / M_PI,
      std::atan2(d.z(), std::hypot(d.x(), d.y())) * 180 / M_PI);
  EXPECT_NEAR(b_after.distance_m, d.norm(), 0.02) << after;
  EXPECT_NEAR(b_after.horizontal_deg, std::atan2(d.y(), d.x()) * 180 / M_PI, 1.0) << after;
  EXPECT_NEAR(b_after.vertical_deg, std::atan2(d.z(), std::hypot(d.x(), d.y())) * 180 / M_PI, 2.0) << after;
  // B sits after the flags and before mypos and the lines.
  EXPECT_LT(after.find("(F2R (pol"), after.find("(B (pol")) << after;
  EXPECT_LT(after.find("(B (pol"), after.find("(mypos")) << after;
  // The monitor frame reports the world's ball, at rest on the ground where the trainer put it.
  std::string frame, last;
  while (!(frame = trainer.Receive(300)).empty()) last = frame;
  EXPECT_NE(last.find("(ball (pos -9.00 0.50 0.04))"), std::string::npos) << last;
  // A kick by the trainer: the ball rolls away and out of sight behind the robot's left.
  trainer.Send("(ball (vel -2 2 0))");
  usleep(50000);
  for (int k = 0; k < 60; ++k) after = cycle();
  while (!(frame = trainer.Receive(300)).empty()) last = frame;
  EXPECT_EQ(last.find("(ball (pos -9.00 0.50"), std::string::npos) << last;
  EXPECT_EQ(after.find("(B (pol"), std::string::npos) << after;
}

// The soccer rules for one agent (server.cc, ApplyRules): in BeforeKickOff the ball stays at the
// centre spot whatever the trainer does, and a robot in the other half is moved back to x = -2.5;
// a kick-off ends in PlayOn when the robot touches the ball.
TEST(Serve, TheRulesHoldTheBallMoveTheRobotBackAndEndTheKickOff) {
  Running server(ReferenceSettings());
  RawClient c(server.port());
  Handshake(c);  // beamed to (-10, 0): BeforeKickOff
  RawClient trainer(server.monitor_port());
  auto cycle = [&] {
    c.Send(kZeros);
    return c.Receive();
  };
  for (int k = 0; k < 3; ++k) cycle();
  std::string frame, last;
  trainer.Send("(ball (pos -9 0.5 0.042) (vel 0 0 0))");
  usleep(50000);
  for (int k = 0; k < 3; ++k) cycle();
  while (!(frame = trainer.Receive(300)).empty()) last = frame;
  EXPECT_NE(last.find("(ball (pos 0.00 0.00 0.04))"), std::string::npos) << "held at the centre spot: " << last;
  // The trainer puts the robot at x = 1, in the other half: the rule moves it to x = -2.5.
  trainer.Send("(agent (unum 1) (team Left) (move 1 2 0.4 -90))");
  usleep(50000);
  std::string m;
  for (int k = 0; k < 4; ++k) m = cycle();
  EXPECT_NE(m.find("(mypos -2.5"), std::string::npos) << m;
  EXPECT_EQ(server.Count("rules: BeforeKickOff, the robot reached into the other half"), 1u);
  // The kick-off: the robot stands at (-1, 0) facing +x and the ball rolls into it.
  trainer.Send("(kickOff Left)(agent (unum 1) (team Left) (move -1 0 0.4 -90))(ball (pos -0.3 0 0.042) (vel -1 0 0))");
  usleep(50000);
  bool play_on = false;
  for (int k = 0; k < 100 && !play_on; ++k) play_on = cycle().find("(pm PlayOn)") != std::string::npos;
  EXPECT_TRUE(play_on);
  EXPECT_EQ(server.Count("rules: the kick-off ends: PlayOn, the robot touched the ball"), 1u);
}

TEST(Serve, ASilentAgentIsDisconnectedAndTheNextServed) {
  Running server(StockSettings(), /*agent_timeout_s=*/0.3);
  RawClient c(server.port());
  Handshake(c);
  // The agent says nothing more: after 0.3 s of wall time the server lets it go.
  ExpectClosed(c);
  ExpectOneLineAndTheNextAgentServed(server, "agent: silent for 0.3 s");
}

}  // namespace
}  // namespace naowalk::server
