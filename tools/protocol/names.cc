#include "tools/protocol/names.h"

#include <stdexcept>
#include <string>

namespace naowalk::protocol {
namespace {

// Scene-graph order of nao_hetero.rsg 4; the other types lack rlj7 (index 16) and llj7 (23).
constexpr JointName kJoints[kMaxJoints] = {
    {"HeadYaw", "hj1", "he1", 1},           {"HeadPitch", "hj2", "he2", -1},
    {"RShoulderPitch", "raj1", "rae1", -1}, {"RShoulderRoll", "raj2", "rae2", 1},
    {"RElbowYaw", "raj3", "rae3", 1},       {"RElbowRoll", "raj4", "rae4", 1},
    {"LShoulderPitch", "laj1", "lae1", -1}, {"LShoulderRoll", "laj2", "lae2", 1},
    {"LElbowYaw", "laj3", "lae3", 1},       {"LElbowRoll", "laj4", "lae4", 1},
    {"RHipYawPitch", "rlj1", "rle1", 1},    {"RHipRoll", "rlj2", "rle2", 1},
    {"RHipPitch", "rlj3", "rle3", -1},      {"RKneePitch", "rlj4", "rle4", -1},
    {"RAnklePitch", "rlj5", "rle5", -1},    {"RAnkleRoll", "rlj6", "rle6", 1},
    {"RToePitch", "rlj7", "rle7", -1},      {"LHipYawPitch", "llj1", "lle1", 1},
    {"LHipRoll", "llj2", "lle2", 1},        {"LHipPitch", "llj3", "lle3", -1},
    {"LKneePitch", "llj4", "lle4", -1},     {"LAnklePitch", "llj5", "lle5", -1},
    {"LAnkleRoll", "llj6", "lle6", 1},      {"LToePitch", "llj7", "lle7", -1},
};

// The same without the toes.
constexpr JointName kJointsNoToes[22] = {
    kJoints[0],  kJoints[1],  kJoints[2],  kJoints[3],  kJoints[4],  kJoints[5],  kJoints[6],  kJoints[7],
    kJoints[8],  kJoints[9],  kJoints[10], kJoints[11], kJoints[12], kJoints[13], kJoints[14], kJoints[15],
    kJoints[17], kJoints[18], kJoints[19], kJoints[20], kJoints[21], kJoints[22],
};

constexpr std::string_view kPlayModes[] = {"BeforeKickOff", "KickOff_Left", "KickOff_Right", "PlayOn", "GameOver"};

}  // namespace

const JointName* JointsOfType(int robot_type, int* count) {
  if (robot_type < 0 || robot_type >= kRobotTypes)
    throw std::out_of_range("robot type: expected 0..4, got " + std::to_string(robot_type));
  if (HasToes(robot_type)) {
    *count = kMaxJoints;
    return kJoints;
  }
  *count = 22;
  return kJointsNoToes;
}

bool HasToes(int robot_type) { return robot_type == 4; }

std::string_view PlayModeName(PlayMode mode) { return kPlayModes[static_cast<int>(mode)]; }

bool ParsePlayMode(std::string_view name, PlayMode* mode) {
  for (int i = 0; i < static_cast<int>(std::size(kPlayModes)); ++i)
    if (kPlayModes[i] == name) {
      *mode = static_cast<PlayMode>(i);
      return true;
    }
  return false;
}

int SceneRobotType(std::string_view path, std::string_view type_atom) {
  if (path == "rsg/agent/nao/nao.rsg") return type_atom.empty() || type_atom == "0" ? 0 : -1;
  if (path != "rsg/agent/nao/nao_hetero.rsg") return -1;
  if (type_atom.size() != 1 || type_atom[0] < '0' || type_atom[0] > '4') return -1;
  return type_atom[0] - '0';
}

}  // namespace naowalk::protocol
