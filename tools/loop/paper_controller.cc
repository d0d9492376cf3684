#include "tools/loop/paper_controller.h"

#include <array>
#include <cmath>
#include <stdexcept>

namespace naowalk::loop {

static_assert(walk::kTickS == kControlPeriodS, "the engine ticks once per control period");

walk::LegGeometry LegGeometryOfModel(const sim::RobotModel& model, int preferred_type) {
  constexpr double kToleranceM = 1e-6;
  const walk::Foot feet[2] = {walk::Foot::kLeft, walk::Foot::kRight};
  const char* foot_links[2] = {"lfoot", "rfoot"};
  // The model's side, once: its leg joints and foot links, and the foot link poses at the zero
  // pose and a bent one (HipRoll and AnkleRoll mirror on the right leg, so both stay in range).
  const walk::LegAngles poses[2] = {{0, 0, 0, 0, 0, 0}, {-0.3, 0.1, -0.5, 1.0, -0.4, -0.1}};
  std::array<std::array<int, 6>, 2> joint{};
  std::array<int, 2> link{};
  for (int f = 0; f < 2; ++f) {
    for (int j = 0; j < 6; ++j) {
      const char* name = walk::kJointNames[walk::FirstLegJoint(feet[f]) + j];
      joint[f][j] = model.FindActuated(name);
      if (joint[f][j] < 0)
        throw std::invalid_argument(model.source + ": expected joint '" + name + "' of a Nao leg, got no such joint");
    }
    link[f] = model.FindLink(foot_links[f]);
    if (link[f] < 0)
      throw std::invalid_argument(model.source + ": expected link '" + foot_links[f] +
                                  "' of a Nao foot, got no such link");
  }
  std::array<std::array<walk::LegAngles, 2>, 2> leg_angles{};   // [pose][foot]
  std::array<std::array<Eigen::Isometry3d, 2>, 2> foot_pose{};  // [pose][foot], in the torso
  for (int p = 0; p < 2; ++p) {
    std::vector<double> q(model.actuated_joints.size(), 0.0);
    for (int f = 0; f < 2; ++f) {
      for (int j = 0; j < 6; ++j) {
        const bool roll = j == 1 || j == 5;
        leg_angles[p][f][j] = f == 1 && roll ? -poses[p][j] : poses[p][j];
        q[joint[f][j]] = leg_angles[p][f][j];
      }
    }
    const std::vector<Eigen::Isometry3d> links = model.LinkPosesInRoot(q);
    for (int f = 0; f < 2; ++f) foot_pose[p][f] = links[link[f]];
  }
  // The first robot type whose sole (roll_to_sole in the foot link) lands where the model's does.
  const int candidates[6] = {preferred_type, 0, 1, 2, 3, 4};
  for (int type : candidates) {
    if (type < 0 || type > 4) continue;
    const walk::LegGeometry g = walk::LegGeometry::ForRobotType(type);
    const Eigen::Vector3d sole_in_foot(g.roll_to_sole.x(), 0.0, g.roll_to_sole.z());
    bool match = true;
    for (int p = 0; p < 2 && match; ++p) {
      for (int f = 0; f < 2 && match; ++f) {
        const walk::Pose3 sole = walk::LegForwardKinematics(g, feet[f], leg_angles[p][f]);
        match = (sole.p - foot_pose[p][f] * sole_in_foot).norm() <= kToleranceM;
      }
    }
    if (match) return g;
  }
  throw std::invalid_argument(model.source +
                              ": expected the legs of a SimSpark Nao of robot type 0..4, got a leg "
                              "geometry that matches none");
}

walk::WalkCommand ToWalkCommand(const StepCommand& command) {
  walk::WalkCommand c;
  c.walk = command.walk;
  c.step_x_m = command.step_x_m;
  c.step_y_m = command.step_y_m;
  c.step_theta_rad = command.step_theta_rad;
  return c;
}

namespace {
walk::WalkParams WithRobotType(walk::WalkParams params, int robot_type) {
  params.robot_type = robot_type;
  return params;
}
}  // namespace

PaperWalkController::PaperWalkController(const sim::RobotModel& model, const walk::WalkParams& params)
    : geometry_(LegGeometryOfModel(model, params.robot_type)),
      engine_(WithRobotType(params, geometry_.robot_type), geometry_),
      servo_{params.servo_kp_per_s, params.servo_latency_compensation},
      actuated_count_(model.actuated_joints.size()) {
  for (int j = 0; j < walk::kJointCount; ++j) {
    model_index_[j] = model.FindActuated(walk::kJointNames[j]);
    if (model_index_[j] < 0)
      throw std::invalid_argument(model.source + ": expected joint '" + walk::kJointNames[j] +
                                  "' for the paper's walk engine, got no such joint");
  }
}

std::vector<double> PaperWalkController::InitialPose() const {
  std::vector<double> q(actuated_count_, 0.0);
  for (int j = 0; j < walk::kJointCount; ++j) q[model_index_[j]] = engine_.stand_pose()[j];
  return q;
}

namespace {
bool AllFinite(const sim::SensorReadings& s) {
  for (double v : s.joint_angle_rad)
    if (!std::isfinite(v)) return false;
  for (double v : s.joint_rate_radps)
    if (!std::isfinite(v)) return false;
  for (const sim::FootSensor& f : s.feet)
    if (!f.force_F.allFinite() || !f.cop_F.allFinite() || !f.force_W.allFinite() || !f.cop_W.allFinite()) return false;
  return std::isfinite(s.time_s) && s.gyro_T.allFinite() && s.accel_T.allFinite();
}
}  // namespace

void PaperWalkController::Reset() { engine_.Reset(); }

void PaperWalkController::Tick(const sim::SensorReadings& sensors, const StepCommand& command, ControllerOutput& out) {
  walk::EngineInput in;
  for (int j = 0; j < walk::kJointCount; ++j) in.q_measured[j] = sensors.joint_angle_rad[model_index_[j]];
  in.gyro_T = sensors.gyro_T;
  in.accel_T = sensors.accel_T;
  for (int side = 0; side < 2; ++side) {
    const sim::FootSensor& f = sensors.feet[side];
    in.feet[side].in_contact = f.in_contact;
    in.feet[side].force_z_n = f.force_F.z();
    // The sensor's foot frame is the ankle-roll link frame; the engine wants the sole frame.
    in.feet[side].cop_F = f.cop_F - geometry_.roll_to_sole;
  }
  in.command = ToWalkCommand(command);
  // A reading the engine does not use (joint rates, the other joints, world-frame foot values)
  // that is not finite still means the whole frame is suspect: the engine then holds its pose.
  in.sensors_valid = AllFinite(sensors);
  last_ = engine_.Tick(in);
  for (int j = 0; j < walk::kJointCount; ++j) out.q_target[model_index_[j]] = last_.q_target[j];
  ControllerTelemetry& t = out.telemetry;
  t.phase = walk::ToString(last_.phase);
  t.support_foot =
      last_.phase == walk::WalkPhase::kSingleSupport ? (last_.support_foot == walk::Foot::kLeft ? 0 : 1) : -1;
  t.step_count = last_.step_count;
  t.pelvis_ref = last_.pelvis_ref_W;
  t.pelvis_est = last_.pelvis_est_W;
  t.zmp_ref = last_.zmp_ref_W;
  t.zmp_meas = last_.zmp_meas_W;
  t.left_foot = last_.left_foot_W;
  t.right_foot = last_.right_foot_W;
  t.next_foothold = last_.next_foothold_W;
  t.fault = last_.fault;
}

}  // namespace naowalk::loop
