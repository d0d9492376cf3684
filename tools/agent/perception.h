// SimSpark's perceptions (rcssserver3d 0.7.x) in naowalk's terms. PerceptionParser reads one
// server message into a Perception, still in SimSpark's units and frames; SensorConversion
// turns that into the sim::SensorReadings naowalk's own world reports, with the same frames,
// signs, units and rounding, so that a loop::Controller cannot tell the server from the world.
//
// SimSpark's frames: torso and foot bodies x right, y forward, z up (naowalk: x forward, y left,
// z up), so v_naowalk = (v.y, -v.x, v.z). Joint angles: q = sign * HJ * pi/180 with the sign of
// models/nao_joint_map.csv. An FRP's centre is relative to its body's centre; naowalk's foot
// sensor is in the ankle-roll link frame, whose body centre is the link's <inertial> origin in
// the URDF (lfoot: (0.03, 0, -0.035) for every type).
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "sim/robot_model.h"
#include "sim/world.h"
#include "tools/agent/sexp.h"
#include "tools/loop/simspark_recording.h"

namespace naowalk::agent {

// One actuated joint of the model as SimSpark names it (model order).
struct AgentJoint {
  std::string name;       // naowalk's (URDF) joint name
  std::string perceptor;  // HJ name, e.g. "llj4"
  std::string effector;   // hinge effector, e.g. "lle4"
  int sign = 1;           // q = sign * HJ; effector value = sign * v
  double velocity_limit_radps = 0.0;
};

// One entry per actuated joint of `model`, in model order. Throws std::invalid_argument naming
// `map_source` and the joint when the map has no row for one of the model's joints.
std::vector<AgentJoint> MapJoints(const sim::RobotModel& model, const std::vector<loop::JointMapEntry>& map,
                                  const std::string& map_source);

// Whether the joints include the toes (type 4's llj7 and rlj7): its FRPs then include lf1 and rf1.
bool HasToes(const std::vector<AgentJoint>& joints);

// An FRP as sent: centre c (m) and force f (N) in its body's SimSpark frame.
struct FrpReading {
  bool present = false;  // SimSpark sends an FRP only while its body touches something
  Eigen::Vector3d c_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d f_n = Eigen::Vector3d::Zero();
};
enum FrpIndex { kFrpLeftFoot = 0, kFrpRightFoot = 1, kFrpLeftToe = 2, kFrpRightToe = 3 };

// The side of the field a team plays, as the server's game state names it.
enum class TeamSide { kUnknown, kLeft, kRight };
// "Left" or "Right", as the trainer's (agent (team ...)) command spells it ("Left" for kUnknown:
// the side an agent plays until told otherwise).
const char* TrainerTeamName(TeamSide side);

// One perception in SimSpark's units and frames.
struct Perception {
  double now_s = 0.0;                                   // server time (time (now X))
  Eigen::Vector3d gyr_degps = Eigen::Vector3d::Zero();  // GYR rt, torso body frame
  Eigen::Vector3d acc_mps2 = Eigen::Vector3d::Zero();   // ACC a, torso body frame
  std::vector<double> hinge_deg;                        // HJ ax per actuated joint, model order
  std::array<FrpReading, 4> frp;                        // lf, rf, lf1, rf1 (FrpIndex)
  // The robot's own pose from a See that carries both (mypos X Y Z) and (myorien DEG): field
  // frame, m and deg. `on_torso`: that See came before the first HJ, where the torso's
  // perceptors are (a head camera's See comes after hj2).
  bool has_pose = false;
  bool pose_on_torso = false;
  Eigen::Vector3d mypos_m = Eigen::Vector3d::Zero();
  double myorien_deg = 0.0;
  // (GS ... (team left|right) ...): the agent's side, sent once, in the perception after init.
  TeamSide side = TeamSide::kUnknown;
};

class PerceptionParser {
 public:
  // `joints` names the HJ perceptors expected in every message; `has_toes` allows lf1/rf1.
  PerceptionParser(std::vector<AgentJoint> joints, bool has_toes);

  // Parses one message into `out`; its vectors keep their capacity, so a reused Perception
  // and parser stop allocating after the first messages. Returns false on a malformed message
  // (numbers must be finite, |x| <= 1e9) or one that lacks time, GYR, ACC or an HJ of the
  // model; error() then names the element,
  // what was expected and what was found. GS is read for the team's side ((team left) or
  // (team right), anything else is malformed); other unknown top-level elements (hear, ...)
  // are skipped once they are well formed.
  bool Parse(std::string_view message, Perception& out);
  const std::string& error() const { return error_; }

 private:
  // Error text is built only here, on the failure path.
  bool Fail(const SexpNode& at, std::string_view element, std::string_view id, const std::string& expected);
  // `list` is (KEY X) or (KEY X Y Z): exactly `count` finite numbers after the key.
  bool ReadNumbers(const SexpNode& list, std::string_view key, int count, double* values, std::string_view element,
                   std::string_view id);
  bool ParseElement(const SexpNode& list, Perception& out, bool* seen_hj);

  std::vector<AgentJoint> joints_;
  bool has_toes_;
  SexpParser sexp_;
  std::string_view text_;
  std::vector<char> hj_seen_;
  std::string error_;
};

// Perception -> sim::SensorReadings as sim::World reports them (see the file comment).
class SensorConversion {
 public:
  // Throws std::invalid_argument when the model lacks a foot link of `sensors.foot_links`.
  SensorConversion(const sim::RobotModel& model, const std::vector<AgentJoint>& joints,
                   const sim::SensorConfig& sensors = {}, double step_s = sim::kControlPeriodS);

  // `time_s` becomes out.time_s. The joint rate is (this angle - the angle converted before) /
  // step, as the world computes it; after ResetRates() the previous angles are `angles_rad`.
  // A toe's FRP (type 4) belongs to its foot: forces add in the foot frame, and the centre is
  // the mean of both centres weighted by each force's magnitude. force_W and cop_W, which no
  // agent can perceive, are set to zero. No allocation once `out` is sized.
  void Convert(const Perception& p, double time_s, sim::SensorReadings& out);
  void ResetRates(const std::vector<double>& angles_rad);

  // Where SimSpark's FRP centre is measured from: the foot body's centre in naowalk's foot
  // link frame, [left, right] (m).
  const Eigen::Vector3d& foot_body_centre(int side) const { return foot_centre_[static_cast<size_t>(side)]; }

 private:
  struct Toe {
    int actuated = -1;  // index of the toe joint among the actuated joints, -1 without toes
    Eigen::Isometry3d T_FJ = Eigen::Isometry3d::Identity();  // toe joint frame in the foot link frame
    Eigen::Vector3d axis_J = Eigen::Vector3d::UnitY();
    Eigen::Vector3d centre_L = Eigen::Vector3d::Zero();  // toe body centre in the toe link frame
  };
  std::vector<int> sign_;
  std::array<Eigen::Vector3d, 2> foot_centre_;
  std::array<Toe, 2> toe_;
  double step_s_;
  std::vector<double> previous_angle_;
  bool have_previous_ = false;
};

// SimSpark frame (x right, y forward, z up) -> naowalk's (x forward, y left, z up), and back.
inline Eigen::Vector3d FromSimSparkFrame(const Eigen::Vector3d& v) { return {v.y(), -v.x(), v.z()}; }
inline Eigen::Vector3d ToSimSparkFrame(const Eigen::Vector3d& v) { return {-v.y(), v.x(), v.z()}; }

}  // namespace naowalk::agent
