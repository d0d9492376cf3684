// What a naowalk agent sends to SimSpark: the handshake messages and, once per perception, every
// hinge effector's velocity followed by (syn), which lets a sync-mode server step.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "tools/agent/perception.h"

namespace naowalk::agent {

// The scene of a heterogeneous Nao (robot types 0..4) on rcssserver3d 0.7.x.
inline constexpr const char* kNaoScene = "rsg/agent/nao/nao_hetero.rsg";
// "(scene PATH TYPE)", sent without (syn): the server builds the robot and answers by itself.
std::string SceneMessage(const std::string& rsg_path, int robot_type);
// "(init (unum N)(teamname NAME))(syn)".
std::string InitMessage(int unum, const std::string& team);
// "(beam X Y DEG)(syn)": field frame, m and degrees.
std::string BeamMessage(double x_m, double y_m, double yaw_deg);

// Trainer commands, sent on the server's monitor port (rcssserver3d's TrainerCommandParser).
// "(playMode PlayOn)": no soccer rule moves a lone player in PlayOn (in BeforeKickOff a player
// in the opponent half is put back 2.5 m).
std::string TrainerPlayOnMessage();
// "(ball (pos X Y 0.0420) (vel 0 0 0))": the ball at rest on the ground at (X, Y), field frame (m),
// with 2 decimals.
std::string TrainerBallMessage(double x_m, double y_m);
// "(agent (unum N) (team Left|Right) (move X Y Z DEG))": puts the torso at (X, Y, Z) upright with
// heading `heading_deg`, the other bodies moved with it, every body at rest
// (SoccerBase::MoveAndRotateAgent, as a beam does, in any play mode and anywhere on the field).
// Field frame, m and degrees. DEG turns the torso body, which faces its own +y: DEG = heading - 90
// (a beam adds the same -90 for the left team).
std::string TrainerMoveMessage(int unum, const std::string& side, double x_m, double y_m, double z_m,
                               double heading_deg);

// TrainerMoveMessage into one reused buffer, for a move every cycle (the settle's): the same
// text, no allocation after the first call. The view stays valid until the next call.
class TrainerMoveWriter {
 public:
  TrainerMoveWriter();
  std::string_view Write(int unum, TeamSide side, double x_m, double y_m, double z_m, double heading_deg);

 private:
  std::string buffer_;
};

// An effector message per cycle into one reused buffer.
class EffectorWriter {
 public:
  explicit EffectorWriter(std::vector<AgentJoint> joints);

  // "(he1 V)(he2 V)...(syn)" with one entry per joint in model order: V = sign * v as a float in %.9g,
  // where v is velocity_radps[i] clamped to the joint's velocity limit, or 0 if it is not
  // finite (or missing). The view stays valid until the next call. No allocation.
  std::string_view Write(const std::vector<double>& velocity_radps);

  // The values actually sent by the last Write(), naowalk's sign (after clamping).
  const std::vector<double>& sent_radps() const { return sent_; }

 private:
  std::vector<AgentJoint> joints_;
  std::vector<double> sent_;
  std::string buffer_;
};

// A team name the server accepts as one atom: 1..64 bytes of [A-Za-z0-9_-].
bool IsValidTeamName(const std::string& team);

}  // namespace naowalk::agent
