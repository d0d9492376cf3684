#include "tests/agent_support.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <stdexcept>

#include "tools/agent/messages.h"
#include "tools/agent/sexp.h"
#include "tools/loop/simspark_recording.h"
#include "tools/protocol/frame.h"

namespace naowalk::agent::testing {
namespace {

using sim::kRadToDeg;  // SimSpark's degrees, as the world rounds them
constexpr int kSessionTimeoutMs = 60000;

std::string Unescape(const std::string& text, const std::string& where) {
  std::string out;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '\\') {
      out += text[i];
      continue;
    }
    if (i + 1 >= text.size()) throw std::runtime_error(where + ": a lone backslash at the end");
    const char c = text[++i];
    if (c == '\\')
      out += '\\';
    else if (c == 'n')
      out += '\n';
    else if (c == 'r')
      out += '\r';
    else if (c == 't')
      out += '\t';
    else if (c == 'x' && i + 2 < text.size()) {
      out += static_cast<char>(std::stoi(text.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      throw std::runtime_error(where + ": unknown escape \\" + std::string(1, c));
    }
  }
  return out;
}

// Reads exactly n bytes within the session timeout; false on EOF, error or timeout.
bool ReadAll(int fd, char* data, size_t n) {
  size_t done = 0;
  while (done < n) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, kSessionTimeoutMs) <= 0) return false;
    const ssize_t got = recv(fd, data + done, n - done, 0);
    if (got <= 0) return false;
    done += static_cast<size_t>(got);
  }
  return true;
}

bool WriteAll(int fd, const char* data, size_t n) {
  while (n > 0) {
    const ssize_t sent = send(fd, data, n, MSG_NOSIGNAL);
    if (sent <= 0) return false;
    data += sent;
    n -= static_cast<size_t>(sent);
  }
  return true;
}

bool WriteMessage(int fd, const std::string& payload) {
  const std::string frame = protocol::EncodeFrame(payload);
  return WriteAll(fd, frame.data(), frame.size());
}

bool ReadMessage(int fd, std::string& payload) {
  unsigned char prefix[protocol::kFramePrefixBytes];
  if (!ReadAll(fd, reinterpret_cast<char*>(prefix), sizeof(prefix))) return false;
  const uint32_t length = protocol::DecodeFrameLength(prefix);
  if (length > (1u << 20)) return false;
  payload.resize(length);
  return ReadAll(fd, payload.data(), length);
}

void Append(std::string& out, const char* format, double a) {
  char text[64];
  std::snprintf(text, sizeof(text), format, a);
  out += text;
}

void AppendVector(std::string& out, const char* key, const Eigen::Vector3d& v) {
  char text[160];
  std::snprintf(text, sizeof(text), "(%s %.2f %.2f %.2f)", key, v.x(), v.y(), v.z());
  out += text;
}

// A socket listening on 127.0.0.1 at a free port; the port in `port`.
int ListenOnLoopback(int& port) {
  const int fd = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  const int one = 1;
  setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof(a);
  if (bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0 || listen(fd, 1) != 0 ||
      getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0)
    throw std::runtime_error(std::string("ReplayServer: ") + std::strerror(errno));
  port = ntohs(a.sin_port);
  return fd;
}

bool IsNumber(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  return !text.empty() && end == text.c_str() + text.size() && std::isfinite(v);
}

// The atoms of list `list` after its name, or nullopt-like false when one is a list.
bool Atoms(const SexpParser& parser, const SexpNode& list, std::vector<std::string>& out) {
  out.clear();
  const int name = list.first_child;
  for (int i = name >= 0 ? parser.node(name).next : -1; i >= 0; i = parser.node(i).next) {
    if (parser.node(i).is_list) return false;
    out.emplace_back(parser.node(i).atom);
  }
  return true;
}

}  // namespace

std::vector<std::string> CheckTrainerMessage(const std::string& message) {
  static const std::set<std::string> kPlayModes = {"BeforeKickOff", "KickOff_Left", "KickOff_Right", "PlayOn"};
  std::vector<std::string> problems;
  SexpParser parser;
  if (!parser.Parse(message)) return {"malformed: " + parser.error()};
  std::vector<std::string> atoms;
  for (int i = parser.first_top(); i >= 0; i = parser.node(i).next) {
    const SexpNode& command = parser.node(i);
    const std::string name(ListName(parser, command));
    if (name == "playMode") {
      if (!Atoms(parser, command, atoms) || atoms.size() != 1 || !kPlayModes.count(atoms[0]))
        problems.push_back("playMode: expected one play mode");
    } else if (name == "agent" || name == "ball") {
      bool placed = false;
      const int first = command.first_child >= 0 ? parser.node(command.first_child).next : -1;
      for (int j = first; j >= 0; j = parser.node(j).next) {
        const SexpNode& part = parser.node(j);
        const std::string key(part.is_list ? ListName(parser, part) : std::string_view("?"));
        const bool ok = part.is_list && Atoms(parser, part, atoms);
        size_t numbers = 0;
        if (ok)
          for (const std::string& a : atoms) numbers += IsNumber(a);
        if (key == "unum" && ok && atoms.size() == 1 && numbers == 1) continue;
        if (key == "team" && ok && atoms.size() == 1 && (atoms[0] == "Left" || atoms[0] == "Right")) continue;
        if ((key == "pos" || key == "vel") && ok && atoms.size() == 3 && numbers == 3) {
          placed = placed || key == "pos";
          continue;
        }
        if (key == "move" && name == "agent" && ok && atoms.size() == 4 && numbers == 4) {
          placed = true;
          continue;
        }
        problems.push_back(name + ": unexpected part \"" + key + "\"");
      }
      if (!placed) problems.push_back(name + ": expected a pos or a move");
    } else {
      problems.push_back("unknown trainer command \"" + name + "\"");
    }
  }
  return problems;
}

std::string ShiftMypos(const std::string& message, double dx_m) {
  std::string out;
  size_t from = 0;
  for (size_t at; (at = message.find("(mypos ", from)) != std::string::npos;) {
    const size_t x_begin = at + 7, x_end = message.find(' ', x_begin);
    out += message.substr(from, x_begin - from);
    char text[32];
    std::snprintf(text, sizeof(text), "%.2f", std::strtod(message.c_str() + x_begin, nullptr) + dx_m);
    out += text;
    from = x_end;
  }
  return out + message.substr(from);
}

std::vector<TranscriptLine> LoadTranscript(const std::string& name) {
  const std::string path = std::string(NAOWALK_SOURCE_DIR) + "/tests/data/simspark/transcripts/" + name;
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": no such file");
  std::vector<TranscriptLine> lines;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.empty() || line[0] == '#') continue;
    const std::string where = path + ":" + std::to_string(number);
    const size_t space = line.find(' ', 2);
    if (line.size() < 4 || (line[0] != 'S' && line[0] != 'A') || line[1] != ' ' || space == std::string::npos)
      throw std::runtime_error(where + ": expected 'S <n> <msg>' or 'A <n> <msg>'");
    lines.push_back({line[0], std::stoi(line.substr(2, space - 2)), Unescape(line.substr(space + 1), where)});
  }
  return lines;
}

std::vector<std::string> ServerMessages(const std::vector<TranscriptLine>& lines) {
  std::vector<std::string> out;
  for (const TranscriptLine& l : lines)
    if (l.from == 'S') out.push_back(l.payload);
  return out;
}

RobotFixture LoadRobot(int robot_type) {
  RobotFixture f;
  const std::string root = NAOWALK_SOURCE_DIR;
  f.model = std::make_shared<const sim::RobotModel>(
      sim::LoadRobotModel(root + "/models/nao_type" + std::to_string(robot_type) + ".urdf"));
  f.joints = MapJoints(*f.model, loop::LoadJointMap(root + "/models/nao_joint_map.csv"), "models/nao_joint_map.csv");
  f.has_toes = HasToes(f.joints);
  return f;
}

std::string WritePerception(const std::vector<AgentJoint>& joints, const std::array<Eigen::Vector3d, 2>& foot_centre,
                            const sim::SensorReadings& s, double now_s, const sim::GroundTruth* mypos) {
  std::string out;
  Append(out, "(time (now %.2f))", now_s);
  out += "(GS (sl 0) (sr 0) (t 0.00) (pm BeforeKickOff))";
  out += "(GYR (n torso) ";
  AppendVector(out, "rt", ToSimSparkFrame(s.gyro_T) * kRadToDeg);
  out += ")(ACC (n torso) ";
  AppendVector(out, "a", ToSimSparkFrame(s.accel_T));
  out += ")";
  if (mypos) {
    out += "(See ";
    AppendVector(out, "mypos", mypos->T_WT.translation());
    Append(out, " (myorien %.2f))", std::atan2(mypos->T_WT.linear()(1, 0), mypos->T_WT.linear()(0, 0)) * kRadToDeg);
  }
  for (size_t i = 0; i < joints.size(); ++i) {
    out += "(HJ (n " + joints[i].perceptor + ") ";
    Append(out, "(ax %.2f))", joints[i].sign * s.joint_angle_rad[i] * kRadToDeg);
  }
  const char* names[2] = {"lf", "rf"};
  for (int side = 0; side < 2; ++side) {
    const sim::FootSensor& f = s.feet[static_cast<size_t>(side)];
    if (!f.in_contact) continue;
    out += std::string("(FRP (n ") + names[side] + ") ";
    AppendVector(out, "c", ToSimSparkFrame(f.cop_F - foot_centre[static_cast<size_t>(side)]));
    out += " ";
    AppendVector(out, "f", ToSimSparkFrame(f.force_F));
    out += ")";
  }
  return out;
}

std::vector<std::string> CheckEffectorReply(const std::string& reply, const std::vector<AgentJoint>& joints) {
  std::vector<std::string> problems;
  const std::string syn = "(syn)";
  if (reply.size() < syn.size() || reply.compare(reply.size() - syn.size(), syn.size(), syn) != 0)
    problems.push_back("does not end with (syn)");
  if (reply.find(syn) != reply.size() - syn.size()) problems.push_back("has more than one (syn)");
  SexpParser parser;
  if (!parser.Parse(reply)) {
    problems.push_back("malformed: " + parser.error());
    return problems;
  }
  std::set<std::string> seen;
  for (int i = parser.first_top(); i >= 0; i = parser.node(i).next) {
    const SexpNode& list = parser.node(i);
    const std::string name(ListName(parser, list));
    if (name == "syn") continue;
    size_t j = 0;
    while (j < joints.size() && joints[j].effector != name) ++j;
    if (j == joints.size()) {
      problems.push_back("unknown effector \"" + name + "\"");
      continue;
    }
    if (!seen.insert(name).second) problems.push_back("effector " + name + " twice");
    const int value = list.first_child >= 0 ? parser.node(list.first_child).next : -1;
    if (value < 0 || parser.node(value).is_list || parser.node(value).next >= 0) {
      problems.push_back(name + ": expected one value");
      continue;
    }
    const std::string text(parser.node(value).atom);
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (end != text.c_str() + text.size() || !std::isfinite(v)) {
      problems.push_back(name + ": not a finite number: " + text);
    } else if (std::abs(v) > joints[j].velocity_limit_radps + 5e-6) {  // printed with 5 decimals
      problems.push_back(name + ": " + text + " beyond the limit " + std::to_string(joints[j].velocity_limit_radps));
    }
  }
  for (const AgentJoint& j : joints)
    if (!seen.count(j.effector)) problems.push_back("effector " + j.effector + " missing");
  return problems;
}

int UnusedPort() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof(a);
  if (bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0 ||
      getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0)
    throw std::runtime_error(std::string("UnusedPort: ") + std::strerror(errno));
  close(fd);
  return ntohs(a.sin_port);
}

ReplayServer::ReplayServer(std::vector<std::string> perceptions, std::vector<AgentJoint> joints, int robot_type,
                           Fault fault, size_t fault_at, bool trainer)
    : perceptions_(std::move(perceptions)),
      joints_(std::move(joints)),
      robot_type_(robot_type),
      fault_(fault),
      fault_at_(fault_at),
      trainer_(trainer) {
  if (fault_ == Fault::kRelocate)
    for (size_t i = fault_at_; i < perceptions_.size(); ++i) perceptions_[i] = ShiftMypos(perceptions_[i], -2.46);
  listen_fd_ = ListenOnLoopback(port_);
  if (trainer_) monitor_fd_ = ListenOnLoopback(monitor_port_);
  thread_ = std::thread([this] { Serve(); });
}

ReplayServer::~ReplayServer() {
  if (thread_.joinable()) thread_.join();
  for (int fd : {listen_fd_, monitor_fd_, trainer_fd_})
    if (fd >= 0) close(fd);
}

void ReplayServer::ReadTrainer(size_t before_reply) {
  if (!trainer_) return;
  pollfd p{trainer_fd_ >= 0 ? trainer_fd_ : monitor_fd_, POLLIN, 0};
  if (trainer_fd_ < 0) {
    if (poll(&p, 1, 0) <= 0) return;
    trainer_fd_ = accept(monitor_fd_, nullptr, nullptr);
    if (trainer_fd_ < 0) return;
    p.fd = trainer_fd_;
  }
  std::string message;
  while (poll(&p, 1, 0) > 0 && (p.revents & (POLLIN | POLLHUP))) {
    if (!ReadMessage(trainer_fd_, message)) {  // closed: a probe; the trainer may come next
      close(trainer_fd_);
      trainer_fd_ = -1;
      ReadTrainer(before_reply);
      return;
    }
    report_.trainer_commands.push_back({before_reply, message});
    for (const std::string& problem : CheckTrainerMessage(message))
      report_.problems.push_back("trainer message before reply " + std::to_string(before_reply) + ": " + problem);
  }
}

bool ReplayServer::SendMonitorState() {
  if (trainer_fd_ < 0) return true;
  static const std::string kState(64 * 1024, 'm');
  // The server's own sends would block; here a full buffer for 5 s is the agent not reading.
  const uint32_t length = htonl(static_cast<uint32_t>(kState.size()));
  std::string frame(reinterpret_cast<const char*>(&length), 4);
  frame += kState;
  size_t done = 0;
  while (done < frame.size()) {
    pollfd p{trainer_fd_, POLLOUT, 0};
    if (poll(&p, 1, 5000) <= 0) {
      report_.problems.push_back("the trainer's connection took no monitor state for 5 s (the agent does not read it)");
      return false;
    }
    const ssize_t sent = send(trainer_fd_, frame.data() + done, frame.size() - done, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (sent <= 0) return true;  // the agent closed the trainer: nothing more to send there
    done += static_cast<size_t>(sent);
  }
  return true;
}

ReplayReport ReplayServer::Finish() {
  if (thread_.joinable()) thread_.join();
  return report_;
}

void ReplayServer::Serve() {
  // The agent: the first connection that sends a message (a probe that only connects, as
  // naowalk tune --server's check does, is let go).
  int fd = -1;
  std::string reply;
  for (int attempt = 0; attempt < 4 && fd < 0; ++attempt) {
    pollfd p{listen_fd_, POLLIN, 0};
    if (poll(&p, 1, kSessionTimeoutMs) <= 0) return;
    fd = accept(listen_fd_, nullptr, nullptr);
    if (fd < 0) return;
    const int one = 1;
    setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
    if (!ReadMessage(fd, reply)) {
      close(fd);
      fd = -1;
    }
  }
  if (fd < 0) return;
  report_.accepted = true;
  const std::string scene = SceneMessage(kNaoScene, robot_type_);
  bool first = true;
  for (size_t next = 0; first || ReadMessage(fd, reply); ++next, first = false) {
    ReadTrainer(next);  // the commands sent before this reply
    report_.replies.push_back(reply);
    const std::string where = "reply " + std::to_string(next) + ": ";
    if (next == 0) {
      if (reply != scene) report_.problems.push_back(where + "expected \"" + scene + "\", got \"" + reply + "\"");
    } else if (next == 1) {
      if (reply.rfind("(init (unum ", 0) != 0 || reply.find("(teamname ") == std::string::npos || reply.size() < 5 ||
          reply.compare(reply.size() - 5, 5, "(syn)") != 0)
        report_.problems.push_back(where + "expected (init (unum N)(teamname T))(syn), got \"" + reply + "\"");
    } else if (next == 2 && !trainer_) {
      if (reply.rfind("(beam ", 0) != 0 || reply.compare(reply.size() - 5, 5, "(syn)") != 0)
        report_.problems.push_back(where + "expected (beam X Y DEG)(syn), got \"" + reply + "\"");
    } else {
      for (const std::string& problem : CheckEffectorReply(reply, joints_)) report_.problems.push_back(where + problem);
    }
    if (next >= perceptions_.size()) break;  // the reply to the last perception
    if (fault_ != Fault::kNone && fault_ != Fault::kRelocate && next == fault_at_) {
      const std::string& m = perceptions_[next];
      if (fault_ == Fault::kSilent) {
        while (ReadMessage(fd, reply)) report_.replies.push_back(reply);  // until the agent gives up
      } else if (fault_ == Fault::kTruncated) {
        const uint32_t length = htonl(static_cast<uint32_t>(m.size()));
        WriteAll(fd, reinterpret_cast<const char*>(&length), 4);
        WriteAll(fd, m.data(), m.size() / 2);
      } else if (fault_ == Fault::kMalformed) {
        WriteMessage(fd, m.substr(0, m.size() / 2));  // cut inside a list: it never closes
        while (ReadMessage(fd, reply)) report_.replies.push_back(reply);
      } else if (fault_ == Fault::kOversized) {
        const unsigned char prefix[4] = {0x80, 0, 0, 0};
        WriteAll(fd, reinterpret_cast<const char*>(prefix), 4);
        while (ReadMessage(fd, reply)) report_.replies.push_back(reply);
      }
      break;  // kDisconnect and the others end here
    }
    if (!SendMonitorState() || !WriteMessage(fd, perceptions_[next])) break;
    ++report_.perceptions_sent;
  }
  if (trainer_ && report_.trainer_commands.empty()) report_.problems.push_back("no trainer command arrived");
  close(fd);
}

}  // namespace naowalk::agent::testing
