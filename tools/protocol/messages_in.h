// What comes to a server, read without allocating on the good path: an agent's message (scene,
// init, beam, hinge effectors, say, syn) and a trainer's on the monitor port (playMode,
// kickOff, agent move/pos, ball, killsim). Bad input is handled as rcssserver3d 0.7.3 handles
// it (../shared/simspark/transcripts/NOTES.md, "Bad-client results"): an unclosed list drops
// the whole message; a stray ")" keeps the lists before it; an unknown predicate is skipped;
// a value that is no number reads as 0 (the server's atof). Each becomes one problem line
// naming what came and what was expected. Std only.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "tools/protocol/names.h"
#include "tools/protocol/sexp.h"

namespace naowalk::protocol {

// One agent message's commands; string views point into the message.
struct AgentCommands {
  bool scene = false;
  std::string_view scene_path, scene_type;  // (scene PATH [TYPE])
  bool init = false;
  int unum = 0;
  std::string_view team;  // (init (unum N) (teamname NAME))
  bool beam = false;
  double beam_x_m = 0.0, beam_y_m = 0.0, beam_deg = 0.0;  // (beam X Y DEG)
  bool syn = false, say = false;
  // (say MESSAGE): the message when it is one atom; empty when it is none or several (the server
  // allows no space in a message).
  std::string_view say_message;
  // (EFFECTOR V), V in rad/s, per joint in JointsOfType order.
  std::array<double, kMaxJoints> velocity_radps{};
  std::array<bool, kMaxJoints> velocity_set{};
};

class AgentMessageParser {
 public:
  // Before the scene a message may only hold a scene (robot_type -1); then the type's effectors.
  explicit AgentMessageParser(int robot_type = -1) { SetRobotType(robot_type); }
  void SetRobotType(int robot_type);
  // Fills `out` with what the server acts on. Returns false when nothing of the message is
  // acted on (malformed before any whole list). problems() lists every expression ignored
  // or read differently, one line each (empty for a good message).
  bool Parse(std::string_view message, AgentCommands* out);
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  void Read(const SexpParser& parser, std::string_view text, AgentCommands* out);
  int robot_type_ = -1;
  const JointName* joints_ = nullptr;
  int joint_count_ = 0;
  SexpParser sexp_, prefix_;
  std::vector<std::string> problems_;
};

// One trainer command; the ones a server acts on.
struct TrainerCommand {
  enum class Kind { kPlayMode, kKickOff, kMoveAgent, kBall, kKillSim } kind = Kind::kPlayMode;
  PlayMode play_mode = PlayMode::kPlayOn;  // kPlayMode; kKickOff: KickOff_Left or _Right
  int unum = 0;                            // kMoveAgent
  bool team_left = true;
  bool has_pos = false, has_rotation = false, has_vel = false;
  std::array<double, 3> pos{}, vel{};  // (pos X Y Z) or (move X Y Z [DEG]), (vel X Y Z), field frame
  double rotation_deg = 0.0;           // move's DEG: the torso body's turn (its forward is +y)
};

class TrainerMessageParser {
 public:
  // Every well-formed command of the message into `out` (cleared first); problems() as above.
  bool Parse(std::string_view message, std::vector<TrainerCommand>* out);
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  SexpParser sexp_;
  std::vector<std::string> problems_;
};

}  // namespace naowalk::protocol
