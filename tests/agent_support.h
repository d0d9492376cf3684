// Test helpers for naowalk agent (tools/agent/): the recorded transcripts, a perception writer
// that turns naowalk's own SensorReadings into a server message, and a loopback server that
// replays recorded perceptions to an agent, checks every reply and can misbehave on purpose.
#pragma once

#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "sim/world.h"
#include "tools/agent/perception.h"

namespace naowalk::agent::testing {

// One message of a transcript: 'S' (server) or 'A' (agent), the index, the unescaped payload.
struct TranscriptLine {
  char from = 'S';
  int index = 0;
  std::string payload;
};
// Reads tests/data/simspark/transcripts/<name>; throws std::runtime_error on a bad line.
std::vector<TranscriptLine> LoadTranscript(const std::string& name);
// The S payloads in order (S 0, S 1, ...).
std::vector<std::string> ServerMessages(const std::vector<TranscriptLine>& lines);

// The joints of robot type N (models/nao_typeN.urdf + models/nao_joint_map.csv).
struct RobotFixture {
  std::shared_ptr<const sim::RobotModel> model;
  std::vector<AgentJoint> joints;
  bool has_toes = false;
};
RobotFixture LoadRobot(int robot_type);

// A perception as SimSpark would send it for these readings: every value in SimSpark's units,
// signs and frames with 2 decimals; an FRP for each foot in contact (the whole foot reading on
// the foot body), `foot_centre` being SensorConversion::foot_body_centre(). Type 0's element
// order (time, GS, GYR, ACC, HJ in model order, FRP). With `mypos`, a torso See with mypos and
// myorien follows ACC.
std::string WritePerception(const std::vector<AgentJoint>& joints, const std::array<Eigen::Vector3d, 2>& foot_centre,
                            const sim::SensorReadings& s, double now_s, const sim::GroundTruth* mypos = nullptr);

// What goes wrong on purpose, instead of sending perception number `at` (counted over the S
// messages, 0 = the first).
enum class Fault {
  kNone,
  kSilent,      // send nothing more, keep the connection open
  kDisconnect,  // close the connection
  kTruncated,   // send the length and half of the message, then close
  kMalformed,   // send a message with an unclosed list
  kOversized,   // send a length prefix of 2 GiB
  kRelocate,    // from this perception on, every mypos is 2.46 m further back in x (soccer rules)
};

// A trainer command the replay server received on its monitor port, and the agent reply it
// came before (the commands act in that reply's cycle).
struct TrainerCommand {
  size_t before_reply = 0;
  std::string command;
};

struct ReplayReport {
  std::vector<std::string> replies;   // every agent message received, in order
  std::vector<std::string> problems;  // replies that broke the protocol, one line each
  size_t perceptions_sent = 0;
  bool accepted = false;  // an agent connected
  std::vector<TrainerCommand> trainer_commands;
};

// Listens on 127.0.0.1 (a free port), serves one agent in its own thread: waits for the
// scene, then answers each agent message with the next recorded perception. It checks the
// handshake (scene with `robot_type`, init, beam), and in every later reply: exactly one
// (syn), at the end; each of the robot's effectors exactly once and nothing else; values
// finite and within the joint's velocity limit. It stops after the last perception and the
// agent's reply to it, when the agent disconnects, or after 60 s.
//
// With `trainer`, it also listens on a monitor port, as rcssserver3d does: the handshake then
// has no beam (reply 2 on are effectors), every trainer message must be known trainer commands
// with well-formed arguments ((playMode M), (agent (unum N) (team Left|Right) (move X Y Z DEG)),
// (ball (pos X Y Z) ...)), and before each perception it sends the trainer 64 KiB of monitor
// state, which an agent that does not read it finds piling up until the server stalls.
class ReplayServer {
 public:
  ReplayServer(std::vector<std::string> perceptions, std::vector<AgentJoint> joints, int robot_type,
               Fault fault = Fault::kNone, size_t fault_at = 0, bool trainer = false);
  ~ReplayServer();
  int port() const { return port_; }
  int monitor_port() const { return monitor_port_; }  // 0 without a trainer
  // Waits for the session to end.
  ReplayReport Finish();

 private:
  void Serve();
  void ReadTrainer(size_t before_reply);
  bool SendMonitorState();
  std::vector<std::string> perceptions_;
  std::vector<AgentJoint> joints_;
  int robot_type_;
  Fault fault_;
  size_t fault_at_;
  bool trainer_;
  int listen_fd_ = -1, monitor_fd_ = -1, trainer_fd_ = -1;
  int port_ = 0, monitor_port_ = 0;
  ReplayReport report_;
  std::thread thread_;
};

// A port on 127.0.0.1 on which nobody listens (bound once, then released).
int UnusedPort();

// The problems of one effector reply (empty if it is valid), as ReplayServer checks it.
std::vector<std::string> CheckEffectorReply(const std::string& reply, const std::vector<AgentJoint>& joints);
// The problems of one trainer message (empty if every command in it is valid).
std::vector<std::string> CheckTrainerMessage(const std::string& message);
// `message` with every (mypos X Y Z) moved by dx in x.
std::string ShiftMypos(const std::string& message, double dx_m);

}  // namespace naowalk::agent::testing
