#include "tools/server/server.h"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <stdexcept>
#include <vector>

#include "sim/world.h"
#include "tools/protocol/frame.h"
#include "tools/protocol/messages_in.h"
#include "tools/protocol/perception_text.h"
#include "tools/protocol/placement.h"
#include "tools/server/field_vision.h"
#include "tools/server/world_perception.h"

namespace naowalk::server {
namespace {

constexpr double kStepS = 0.02;       // one server cycle
constexpr int kPollMs = 50;           // how often the loop looks at Stop() and the agent's silence
constexpr int kSendTimeoutMs = 5000;  // an agent that takes no perception for this long is gone
constexpr int kAnyMessageCycles = 5;  // agentaspect.cpp: `mIsSynced || mPerceptorCycle < 5`
constexpr size_t kMaxMonitors = 8;

double SecondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

int Listen(const std::string& host, int port, int* bound_port) {
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE;
  addrinfo* found = nullptr;
  const std::string where = host + ":" + std::to_string(port);
  if (getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &found) != 0 || !found)
    throw std::runtime_error(where + ": expected an IPv4 address or host name to listen on");
  const int fd = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  const int one = 1;
  setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  const bool ok = bind(fd, found->ai_addr, found->ai_addrlen) == 0 && listen(fd, 4) == 0;
  freeaddrinfo(found);
  sockaddr_in a{};
  socklen_t len = sizeof(a);
  if (!ok || getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
    const std::string why = std::strerror(errno);
    close(fd);
    throw std::runtime_error(where + ": expected a free port to listen on, got " + why +
                             " (another server on this port?)");
  }
  *bound_port = ntohs(a.sin_port);
  return fd;
}

// A peer's socket and the frames read from it.
struct Peer {
  explicit Peer(int fd_, size_t max_bytes) : fd(fd_), frames(max_bytes) {}
  int fd = -1;
  protocol::FrameDecoder frames;
  std::string unsent;  // the part of a monitor frame the socket did not take yet
};

// Sends a whole frame within kSendTimeoutMs; false if the peer is gone or does not read.
bool SendFrame(int fd, std::string_view payload) {
  unsigned char prefix[protocol::kFramePrefixBytes];
  protocol::EncodeFrameLength(static_cast<uint32_t>(payload.size()), prefix);
  iovec parts[2] = {{prefix, sizeof(prefix)}, {const_cast<char*>(payload.data()), payload.size()}};
  size_t left = sizeof(prefix) + payload.size();
  int part = 0;
  while (left > 0) {
    msghdr m{};
    m.msg_iov = parts + part;
    m.msg_iovlen = static_cast<size_t>(2 - part);
    const ssize_t n = sendmsg(fd, &m, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      pollfd p{fd, POLLOUT, 0};
      if (poll(&p, 1, kSendTimeoutMs) <= 0) return false;
      continue;
    }
    if (n <= 0) return false;
    left -= static_cast<size_t>(n);
    for (size_t done = static_cast<size_t>(n); done > 0 && part < 2;) {
      const size_t take = std::min(done, parts[part].iov_len);
      parts[part].iov_base = static_cast<char*>(parts[part].iov_base) + take;
      parts[part].iov_len -= take;
      done -= take;
      if (parts[part].iov_len == 0) ++part;
    }
  }
  return true;
}

enum class ReadResult { kOk, kClosed, kError };
// Reads what the socket holds into the peer's decoder, without waiting.
ReadResult ReadAvailable(Peer& peer) {
  char chunk[16384];
  for (;;) {
    const ssize_t n = recv(peer.fd, chunk, sizeof(chunk), MSG_DONTWAIT);
    if (n > 0) {
      peer.frames.Feed(chunk, static_cast<size_t>(n));
      continue;
    }
    if (n == 0) return ReadResult::kClosed;
    if (errno == EINTR) continue;
    if (errno == EAGAIN || errno == EWOULDBLOCK) return ReadResult::kOk;
    return ReadResult::kError;
  }
}

std::string Quoted(std::string_view text) {
  std::string out = "\"" + protocol::Excerpt(text, 0, 80) + "\"";
  return out;
}

}  // namespace

PerceptionSettings StockSettings() { return PerceptionSettings{}; }

PerceptionSettings ReferenceSettings() {
  PerceptionSettings s;
  s.vision_interval = 1;
  s.sense_mypos = s.sense_myorien = true;
  s.vision_noise = false;
  s.beam_noise_xy_m = s.beam_noise_deg = 0.0;
  return s;
}

// One agent's game: its world and everything the server keeps for it.
struct Session {
  int robot_type = 0;
  const protocol::JointName* joints = nullptr;  // the type's table
  std::unique_ptr<sim::World> world;
  std::unique_ptr<WorldPerception> perception;
  std::unique_ptr<protocol::PerceptionWriter> writer;
  std::unique_ptr<VisionNoise> vision_noise;  // null without addNoise
  protocol::PerceptionText text;
  std::vector<double> velocity_radps;  // per actuated joint: what the hinge effectors hold
  long perceptions_sent = 0;
  long cycles = 0;
  int unum = 0;
  std::string team;
  bool identity_pending = false;
  // The agent's say: realised in the cycle of its message, heard by itself in the perception
  // after the next (said -> heard -> the perception's hear).
  std::string said, heard;
  protocol::PlayMode play_mode = protocol::PlayMode::kBeforeKickOff;
  long mode_cycles = 0;  // cycles since the play mode last changed
  long game_cycles = 0;  // the game clock, in cycles
  // What acts after this cycle's step.
  bool init_pending = false, beam_pending = false;
  double beam_x = 0, beam_y = 0, beam_deg = 0;
  uint64_t noise = 0;  // the beam noise's generator (splitmix64)
};

struct Server::Impl {
  ServeOptions o;
  int agent_listen = -1, monitor_listen = -1, port = 0, monitor_port = 0;
  std::unique_ptr<Peer> agent;
  std::vector<std::unique_ptr<Peer>> monitors;
  std::map<int, std::shared_ptr<const sim::RobotModel>> models;
  protocol::AgentMessageParser agent_parser;
  protocol::AgentCommands commands;
  protocol::TrainerMessageParser trainer_parser;
  std::vector<protocol::TrainerCommand> trainer_commands, pending_trainer;
  protocol::SexpWriter monitor_text{512};
  Session s;
  bool killed = false;
  std::chrono::steady_clock::time_point last_agent_message;

  void Log(const std::string& line) const {
    if (o.log) {
      o.log(line);
    } else {
      std::fprintf(stderr, "naowalk serve: %s\n", line.c_str());
      std::fflush(stderr);
    }
  }
  std::string Where() const {
    return "agent (perception " + std::to_string(s.perceptions_sent) + ", cycle " + std::to_string(s.cycles) + ")";
  }

  double Uniform(double half_width) {  // splitmix64 -> [-half_width, half_width)
    if (half_width <= 0) return 0.0;
    uint64_t z = (s.noise += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    return ((z >> 11) * (1.0 / 9007199254740992.0) * 2.0 - 1.0) * half_width;
  }

  void EndSession(const std::string& why) {
    if (!agent) return;
    if (s.world) {
      const Eigen::Vector3d p = s.world->ground_truth().T_WT.translation();
      char text[200];
      std::snprintf(text, sizeof(text), "; %ld cycles, the torso at (%.2f, %.2f, %.2f), trajectory_hash %016llx",
                    s.cycles, p.x(), p.y(), p.z(), static_cast<unsigned long long>(s.world->trajectory_hash()));
      Log(why + text);
    } else {
      Log(why);
    }
    close(agent->fd);
    agent.reset();
  }

  void AcceptAgent() {
    const int fd = accept4(agent_listen, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) return;
    if (agent) {
      static const std::string kLine =
          "(error \"naowalk serve plays one agent per process and one is connected: start another naowalk serve "
          "on other ports\")";
      SendFrame(fd, kLine);
      close(fd);
      Log("a second agent connected while one plays: told it so and closed it (one agent per process)");
      return;
    }
    const int one = 1;
    setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
    agent = std::make_unique<Peer>(fd, o.max_message_bytes);
    s = Session{};
    s.noise = o.seed * 0x2545f4914f6cdd1dULL + 1;
    agent_parser.SetRobotType(-1);
    last_agent_message = std::chrono::steady_clock::now();
    Log("an agent connected; expecting (scene rsg/agent/nao/nao_hetero.rsg TYPE)");
  }

  void AcceptMonitor() {
    const int fd = accept4(monitor_listen, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) return;
    if (monitors.size() >= kMaxMonitors) {
      close(fd);
      Log("a monitor connected beyond the " + std::to_string(kMaxMonitors) + " served: closed");
      return;
    }
    const int one = 1;
    setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
    monitors.push_back(std::make_unique<Peer>(fd, o.max_message_bytes));
  }

  // Every monitor's messages so far become pending trainer commands; closed monitors go.
  void DrainMonitors() {
    for (size_t i = 0; i < monitors.size();) {
      Peer& m = *monitors[i];
      const ReadResult r = ReadAvailable(m);
      std::string_view payload;
      protocol::FrameDecoder::Result f;
      while ((f = m.frames.Next(&payload)) == protocol::FrameDecoder::Result::kFrame) {
        trainer_parser.Parse(payload, &trainer_commands);
        for (const std::string& p : trainer_parser.problems()) Log("monitor: " + p);
        for (const protocol::TrainerCommand& c : trainer_commands) {
          if (c.kind == protocol::TrainerCommand::Kind::kKillSim) {
            killed = true;
            Log("monitor: (killsim): ending");
          }
          pending_trainer.push_back(c);
        }
      }
      bool drop = r != ReadResult::kOk;
      if (f == protocol::FrameDecoder::Result::kOversized) {
        Log("monitor: expected a length prefix of 1.." + std::to_string(o.max_message_bytes) + " bytes, got " +
            std::to_string(m.frames.oversized_length()) + ": closed");
        drop = true;
      }
      if (drop) {
        close(m.fd);
        monitors.erase(monitors.begin() + static_cast<long>(i));
      } else {
        ++i;
      }
    }
  }

  // The per-cycle monitor state; a monitor that does not read it misses frames, never stalls us.
  void SendMonitorState() {
    if (monitors.empty() || !s.world) return;
    const Eigen::Vector3d p = s.world->ground_truth().T_WT.translation();
    monitor_text.Clear();
    monitor_text.Open("naowalk_monitor").Open("time").Fixed2(s.cycles * kStepS).Close();
    monitor_text.Pair2("t", s.game_cycles * kStepS).Pair("pm", protocol::PlayModeName(s.play_mode));
    monitor_text.Open("agent").Open("unum").Integer(s.unum).Close().Pair("team", "Left");
    monitor_text.Triple2("pos", p.x(), p.y(), p.z()).Close();
    const Eigen::Vector3d ball = s.world->ball().p_W;
    monitor_text.Open("ball").Triple2("pos", ball.x(), ball.y(), ball.z()).Close().Close();
    const std::string_view text = monitor_text.text();
    for (auto& m : monitors) {
      if (!m->unsent.empty()) {  // flush what is left of the last frame first
        const ssize_t n = send(m->fd, m->unsent.data(), m->unsent.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
        if (n > 0) m->unsent.erase(0, static_cast<size_t>(n));
        if (!m->unsent.empty()) continue;
      }
      unsigned char prefix[protocol::kFramePrefixBytes];
      protocol::EncodeFrameLength(static_cast<uint32_t>(text.size()), prefix);
      iovec parts[2] = {{prefix, sizeof(prefix)}, {const_cast<char*>(text.data()), text.size()}};
      msghdr h{};
      h.msg_iov = parts;
      h.msg_iovlen = 2;
      const ssize_t n = sendmsg(m->fd, &h, MSG_NOSIGNAL | MSG_DONTWAIT);
      const size_t total = sizeof(prefix) + text.size();
      if (n >= 0 && static_cast<size_t>(n) < total) {
        std::string frame(reinterpret_cast<const char*>(prefix), sizeof(prefix));
        frame += text;
        m->unsent = frame.substr(static_cast<size_t>(n));
      }
    }
  }

  bool Scene(std::string_view message) {
    if (!agent_parser.Parse(message, &commands) || !commands.scene) {
      Log("agent: expected (scene rsg/agent/nao/nao_hetero.rsg TYPE) first, got " + Quoted(message) + ": ignored");
      return true;
    }
    const int type = protocol::SceneRobotType(commands.scene_path, commands.scene_type);
    if (type < 0) {
      EndSession("agent: expected the scene rsg/agent/nao/nao_hetero.rsg 0..4 or rsg/agent/nao/nao.rsg, got " +
                 Quoted(message) + ": closed");
      return false;
    }
    auto& model = models[type];
    if (!model)
      model = std::make_shared<const sim::RobotModel>(
          sim::LoadRobotModel(o.models_dir + "/nao_type" + std::to_string(type) + ".urdf"));
    s.robot_type = type;
    int count = 0;
    s.joints = protocol::JointsOfType(type, &count);
    s.world = std::make_unique<sim::World>(model, o.world, o.seed);
    s.perception = std::make_unique<WorldPerception>(*model, type, o.world.sensors);
    s.writer = std::make_unique<protocol::PerceptionWriter>(type);
    if (o.perception.vision_noise) {
      VisionNoiseSettings noise;
      s.vision_noise = std::make_unique<VisionNoise>(noise, o.seed);
    } else {
      s.vision_noise.reset();
    }
    s.velocity_radps.assign(model->actuated_joints.size(), 0.0);
    sim::BeamPose pose;
    pose.x_m = protocol::kScenePlacement.x_m;
    pose.y_m = protocol::kScenePlacement.y_m;
    pose.yaw_rad = protocol::kScenePlacement.yaw_rad;
    pose.torso_z_m = protocol::kScenePlacement.torso_z_m;
    s.world->Beam(pose);
    agent_parser.SetRobotType(type);
    Log("agent: scene " + std::string(commands.scene_path) + " " + std::to_string(type) + ", robot type " +
        std::to_string(type));
    return SendPerception();
  }

  bool SendPerception() {
    protocol::PerceptionText& t = s.text;
    t.now_s = s.cycles * kStepS;
    t.gs.identity = s.identity_pending;
    s.identity_pending = false;
    t.gs.unum = s.unum;
    t.gs.team_left = true;
    t.gs.game_time_s = s.game_cycles * kStepS;
    t.gs.play_mode = s.play_mode;
    t.hear.present = !s.heard.empty();
    t.hear.team = s.team;
    t.hear.game_time_s = t.gs.game_time_s;
    t.hear.message = s.heard;
    s.perception->Fill(s.world->sensors(), &t);
    const PerceptionSettings& v = o.perception;
    t.see.present = v.vision_interval > 0 && s.perceptions_sent % v.vision_interval == 0;
    t.see.has_mypos = t.see.present && v.sense_mypos;
    t.see.has_myorien = t.see.present && v.sense_myorien;
    if (t.see.present) {
      const Eigen::Isometry3d T_WC = s.perception->CameraPose(*s.world);
      VisionNoise* noise = s.vision_noise.get();
      SeeField(T_WC, &t.see, noise);
      SeeBall(T_WC, s.world->ball().p_W, &t.see, noise);
      t.see.player_count = 0;
      if (s.unum != 0) s.perception->SeeOwnBody(*s.world, T_WC, s.team, s.unum, &t.see, noise);
    } else {
      t.see.object_count = t.see.player_count = t.see.line_count = 0;
    }
    if (t.see.has_mypos) {
      const Eigen::Vector3d head = s.perception->HeadPosition(*s.world);
      t.see.mypos_m = {head.x(), head.y(), head.z()};
    }
    if (t.see.has_myorien) {
      const Eigen::Matrix3d R = s.world->ground_truth().T_WT.linear();
      t.see.myorien_deg = std::atan2(R(1, 0), R(0, 0)) * 180.0 / M_PI;
    }
    if (!SendFrame(agent->fd, s.writer->Write(t))) {
      EndSession("agent: took no perception for " + std::to_string(kSendTimeoutMs / 1000) +
                 " s, or closed: " + "disconnected at " + Where());
      return false;
    }
    ++s.perceptions_sent;
    return true;
  }

  double Heading() const {
    const Eigen::Matrix3d R = s.world->ground_truth().T_WT.linear();
    return std::atan2(R(1, 0), R(0, 0));
  }

  // What acts between this cycle's step and the next: init, beam, the trainer's commands.
  void ApplyPending() {
    if (s.init_pending) {
      s.init_pending = false;
      s.identity_pending = true;
      s.world->Move(protocol::kInitPlacement.x_m, protocol::kInitPlacement.y_m, protocol::kInitPlacement.yaw_rad,
                    protocol::kInitPlacement.torso_z_m);
    }
    if (s.beam_pending) {
      s.beam_pending = false;
      const bool allowed = s.play_mode == protocol::PlayMode::kBeforeKickOff;
      if (!allowed) {
        Log("agent: (beam) in play mode " + std::string(protocol::PlayModeName(s.play_mode)) +
            ": ignored, as the server allows a beam in BeforeKickOff only");
      } else {
        const double x = s.beam_x + Uniform(o.perception.beam_noise_xy_m);
        const double y = s.beam_y + Uniform(o.perception.beam_noise_xy_m);
        const double deg = s.beam_deg + Uniform(o.perception.beam_noise_deg);
        s.world->Move(x, y, deg * M_PI / 180.0, -1.0);
      }
    }
    for (const protocol::TrainerCommand& c : pending_trainer) {
      using Kind = protocol::TrainerCommand::Kind;
      if (c.kind == Kind::kPlayMode || c.kind == Kind::kKickOff) {
        if (s.play_mode != c.play_mode) s.mode_cycles = 0;
        s.play_mode = c.play_mode;
      } else if (c.kind == Kind::kBall) {
        // At rest but for the velocity given; without (pos) where it is.
        const Eigen::Vector3d p = c.has_pos ? Eigen::Vector3d(c.pos[0], c.pos[1], c.pos[2]) : s.world->ball().p_W;
        const Eigen::Vector3d v = c.has_vel ? Eigen::Vector3d(c.vel[0], c.vel[1], c.vel[2]) : Eigen::Vector3d::Zero();
        s.world->SetBall(p, v);
      } else if (c.kind == Kind::kMoveAgent) {
        if (c.unum != s.unum || !c.team_left || s.unum == 0) {
          Log("monitor: (agent (unum " + std::to_string(c.unum) + ") (team " + (c.team_left ? "Left" : "Right") +
              ") ...): expected unum " + std::to_string(s.unum) + " of team Left, the one agent: ignored");
          continue;
        }
        if (!c.has_pos) continue;
        const double yaw = c.has_rotation ? protocol::MoveHeadingRad(c.rotation_deg) : Heading();
        s.world->Move(c.pos[0], c.pos[1], yaw, c.pos[2]);
      }
    }
    pending_trainer.clear();
  }

  // One agent message: the effectors act now; with (syn), or in the first cycles, a cycle runs.
  bool AgentMessage(std::string_view message) {
    last_agent_message = std::chrono::steady_clock::now();
    if (!s.world) return Scene(message);
    agent_parser.Parse(message, &commands);
    for (const std::string& p : agent_parser.problems()) Log("agent: " + p);
    if (commands.scene) Log("agent: a second (scene): ignored (one robot per agent)");
    for (int t = 0; t < s.perception->joint_count(); ++t)
      if (commands.velocity_set[static_cast<size_t>(t)]) {
        const int a = s.perception->actuated(t);
        s.velocity_radps[static_cast<size_t>(a)] = s.joints[t].sign * commands.velocity_radps[static_cast<size_t>(t)];
      }
    if (commands.init) {
      if (s.unum != 0) {
        Log("agent: a second (init): ignored");
      } else {
        s.unum = commands.unum;
        s.team = std::string(commands.team);
        s.init_pending = true;
      }
    }
    if (commands.say) Say(commands.say_message);
    if (commands.beam) {
      s.beam_pending = true;
      s.beam_x = commands.beam_x_m;
      s.beam_y = commands.beam_y_m;
      s.beam_deg = commands.beam_deg;
    }
    if (!commands.syn && s.perceptions_sent >= kAnyMessageCycles) return true;
    return Cycle();
  }

  // SoccerRuleAspect's rules for one agent of the left team, after the cycle's step (they show,
  // as the trainer's moves, in the perception after the next):
  //   BeforeKickOff: the ball is held at the centre spot (UpdateBeforeKickOff's MoveBall), and once
  //     the agent has its team, a robot reaching into the right half (its colliders' box past
  //     x = 0) is moved back to x = -2.5 (ClearPlayers with FreeKickMoveDist 2.5).
  //   KickOff_Left / KickOff_Right: PlayOn once the robot touches the ball, or after
  //     RuleDropBallTime (15 s, a drop ball where the ball is).
  void ApplyRules() {
    ++s.mode_cycles;
    if (s.play_mode == protocol::PlayMode::kBeforeKickOff) {
      if (s.world->has_ball()) s.world->SetBall(Eigen::Vector3d(0, 0, o.world.ball.radius_m), Eigen::Vector3d::Zero());
      if (s.unum == 0 || s.init_pending) return;
      constexpr double kFreeKickMoveDistM = 2.5;
      const Eigen::AlignedBox2d extent = s.world->robot_extent_xy();
      if (extent.max().x() > 0.0) {
        const Eigen::Vector3d torso = s.world->ground_truth().T_WT.translation();
        s.world->ShiftRobot(Eigen::Vector3d(-kFreeKickMoveDistM - torso.x(), 0.0, 0.0));
        Log("rules: BeforeKickOff, the robot reached into the other half (x " + std::to_string(extent.max().x()) +
            "): moved back to x = -2.5, as the server's ClearPlayers does");
      }
    } else if (s.play_mode == protocol::PlayMode::kKickOffLeft || s.play_mode == protocol::PlayMode::kKickOffRight) {
      const long kDropBallCycles = std::lround(15.0 / kStepS);  // RuleDropBallTime 15 s
      const bool touched = s.world->has_ball() && s.world->ball_touched_robot();
      if (touched || s.mode_cycles > kDropBallCycles) {
        s.play_mode = protocol::PlayMode::kPlayOn;
        s.mode_cycles = 0;
        Log(std::string("rules: the kick-off ends: PlayOn, ") +
            (touched ? "the robot touched the ball" : "a drop ball after 15 s (RuleDropBallTime)"));
      }
    }
  }

  // soccerruleaspect.cpp and sayeffector.cpp: a message of 1..20 printable characters without
  // a space or a parenthesis is heard; any other is dropped (the server logs the characters).
  void Say(std::string_view message) {
    constexpr size_t kMaxSayCharacters = 20;
    const bool printable = std::all_of(message.begin(), message.end(), [](char c) { return c > 0x20 && c < 0x7f; });
    if (message.empty() || message.size() > kMaxSayCharacters || !printable) {
      Log("agent: (say " + std::string(message) + "): expected one word of 1 to 20 printable characters without " +
          "spaces or parentheses: dropped, as the server drops it");
      return;
    }
    s.said.assign(message);
  }

  bool Cycle() {
    DrainMonitors();
    s.world->SetJointVelocityCommands(s.velocity_radps);
    // The soccer rules run while the game does (SoccerRuleAspect: not in a paused BeforeKickOff
    // or GameOver): the self-collision rule among them.
    const bool game_runs =
        s.play_mode != protocol::PlayMode::kBeforeKickOff && s.play_mode != protocol::PlayMode::kGameOver;
    s.world->SetSelfCollisionRuleActive(game_runs);
    const int collisions_before = s.world->self_collisions();
    s.world->Step();
    if (game_runs && s.world->self_collisions() > 0 && collisions_before == 0)
      Log("rules: a self-collision at game time " + std::to_string(s.game_cycles * kStepS) +
          " s: the joints of both limbs frozen for " + std::to_string(o.world.self_collision_rule.frozen_s) +
          " s (SelfCollisionJointFrozenTime), as the server freezes them");
    ++s.cycles;
    if (game_runs) ++s.game_cycles;
    if (!SendPerception()) return false;
    s.heard.swap(s.said);
    s.said.clear();
    SendMonitorState();
    ApplyRules();
    ApplyPending();
    last_hash_out = s.world->trajectory_hash();
    return true;
  }
  uint64_t last_hash_out = 0;

  // Reads the agent's socket; false when the session ended.
  bool ServeAgent() {
    const ReadResult r = ReadAvailable(*agent);
    std::string_view payload;
    protocol::FrameDecoder::Result f;
    while (agent && (f = agent->frames.Next(&payload)) == protocol::FrameDecoder::Result::kFrame)
      if (!AgentMessage(payload)) return false;
    if (!agent) return false;
    if (f == protocol::FrameDecoder::Result::kOversized) {
      EndSession("agent: expected a length prefix of 1.." + std::to_string(o.max_message_bytes) + " bytes, got " +
                 std::to_string(agent->frames.oversized_length()) + " at " + Where() +
                 ": closed (the stream cannot be read past it)");
      return false;
    }
    if (r != ReadResult::kOk) {
      const size_t pending = agent->frames.pending_bytes();
      EndSession(pending > 0 ? "agent: closed the connection inside a message (" + std::to_string(pending) +
                                   " bytes of an unfinished frame) at " + Where()
                             : "agent: closed the connection at " + Where());
      return false;
    }
    return true;
  }
};

Server::Server(ServeOptions options) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.o = std::move(options);
  m.o.world.ball.enabled = true;  // the real server's field always has its ball
  if (m.o.perception.vision_interval < 0)
    throw std::invalid_argument("vision interval: expected 0 (never) or more cycles, got " +
                                std::to_string(m.o.perception.vision_interval));
  m.agent_listen = Listen(m.o.host, m.o.port, &m.port);
  try {
    m.monitor_listen = Listen(m.o.host, m.o.monitor_port, &m.monitor_port);
  } catch (...) {
    close(m.agent_listen);
    throw;
  }
}

Server::~Server() {
  Impl& m = *impl_;
  if (m.agent) close(m.agent->fd);
  for (auto& p : m.monitors) close(p->fd);
  for (int fd : {m.agent_listen, m.monitor_listen})
    if (fd >= 0) close(fd);
}

int Server::port() const { return impl_->port; }
int Server::monitor_port() const { return impl_->monitor_port; }

int Server::Run() {
  Impl& m = *impl_;
  int served = 0;
  while (!stop_ && !m.killed) {
    std::array<pollfd, 3 + kMaxMonitors> fds{};
    size_t n = 0;
    fds[n++] = {m.agent_listen, POLLIN, 0};
    fds[n++] = {m.monitor_listen, POLLIN, 0};
    const size_t agent_at = n;
    if (m.agent) fds[n++] = {m.agent->fd, POLLIN, 0};
    const size_t monitors_at = n;
    for (auto& p : m.monitors) fds[n++] = {p->fd, POLLIN, 0};
    const int ready = poll(fds.data(), n, kPollMs);
    if (ready < 0 && errno != EINTR) break;
    if (fds[0].revents & POLLIN) {
      const bool had = static_cast<bool>(m.agent);
      m.AcceptAgent();
      if (!had && m.agent) ++served;
    }
    if (fds[1].revents & POLLIN) m.AcceptMonitor();
    bool monitors_ready = false;
    for (size_t i = monitors_at; i < n; ++i) monitors_ready = monitors_ready || fds[i].revents;
    // Trainer commands wait for the agent's next cycle; a (killsim) acts at once.
    if (monitors_ready) m.DrainMonitors();
    if (m.agent && agent_at < monitors_at && fds[agent_at].revents) {
      m.ServeAgent();
      last_hash_ = m.last_hash_out;
      last_cycles_ = m.s.cycles;
    } else if (m.agent && SecondsSince(m.last_agent_message) > m.o.agent_timeout_s) {
      char text[64];
      std::snprintf(text, sizeof(text), "%g s", m.o.agent_timeout_s);
      m.EndSession("agent: silent for " + std::string(text) + " at " + m.Where() +
                   ": expected its next message (with (syn)); disconnected");
    }
  }
  if (m.agent) m.EndSession("ending: the agent is disconnected at " + m.Where());
  return served;
}

}  // namespace naowalk::server
