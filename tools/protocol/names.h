// The names of rcssserver3d 0.7.3's Nao, one table for both ends: per joint its URDF name
// (models/nao_joint_map.csv), the hinge perceptor (HJ) and effector, and naowalk's sign; the
// foot-pressure (FRP) names; the play modes; the scenes. Std only.
#pragma once

#include <array>
#include <string_view>

namespace naowalk::protocol {

constexpr int kRobotTypes = 5;  // nao_hetero.rsg 0..4
constexpr int kMaxJoints = 24;  // type 4: 22 + the two toes

struct JointName {
  std::string_view urdf;       // naowalk's joint name, e.g. "LKneePitch"
  std::string_view perceptor;  // e.g. "llj4"
  std::string_view effector;   // e.g. "lle4"
  int sign = 1;                // naowalk's angle = sign * HJ (rad), effector value = sign * v
};

// The joints of `robot_type` (0..4) in the order the server writes their HJ (its scene graph:
// head, right arm, left arm, right leg, left leg); types 0-3 have 22, type 4 has 24 (the toes
// rlj7 and llj7 end each leg). `count` receives the number. Throws std::out_of_range for another type.
const JointName* JointsOfType(int robot_type, int* count);
bool HasToes(int robot_type);

// FRP names, indexed as FrpIndex: lf, rf, lf1, rf1 (the toes, type 4).
constexpr std::array<std::string_view, 4> kFrpNames = {"lf", "rf", "lf1", "rf1"};

// rcssserver3d's play modes (soccertypes.h), by the names GS's pm and the trainer use.
enum class PlayMode {
  kBeforeKickOff,
  kKickOffLeft,
  kKickOffRight,
  kPlayOn,
  kGameOver,
};
std::string_view PlayModeName(PlayMode mode);
// false for a name that is none of them.
bool ParsePlayMode(std::string_view name, PlayMode* mode);

// The robot type a (scene PATH [TYPE]) asks for: rsg/agent/nao/nao_hetero.rsg with TYPE 0..4, or
// rsg/agent/nao/nao.rsg (type 0, no TYPE). -1 for any other scene or type.
int SceneRobotType(std::string_view path, std::string_view type_atom);

}  // namespace naowalk::protocol
