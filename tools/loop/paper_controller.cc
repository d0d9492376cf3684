#include "tools/loop/paper_controller.h"

#include <cmath>
#include <stdexcept>

namespace naowalk::loop {

PaperWalkController::PaperWalkController(const sim::RobotModel& model, const walk::WalkParams& params)
    : geometry_(walk::LegGeometry::ForRobotType(params.robot_type)),
      engine_(params, geometry_),
      servo_(model, sim::AgentServoSettings{params.servo_kp_per_s, params.servo_latency_compensation, walk::kTickS}),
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

void PaperWalkController::Reset() {
  engine_.Reset();
  servo_.Reset();
}

void PaperWalkController::Tick(const sim::SensorReadings& sensors, const walk::WalkCommand& command,
                               ControllerOutput& out) {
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
  in.command = command;
  // A reading the engine does not use (joint rates, the other joints, world-frame foot values)
  // that is not finite still means the whole frame is suspect: the engine then holds its pose.
  in.sensors_valid = AllFinite(sensors);
  last_ = engine_.Tick(in);
  for (int j = 0; j < walk::kJointCount; ++j) out.q_target[model_index_[j]] = last_.q_target[j];
  servo_.Compute(sensors.joint_angle_rad, out.q_target, out.joint_velocity_radps);
  ControllerTelemetry& t = out.telemetry;
  t.phase = walk::ToString(last_.phase);
  t.support_foot = last_.phase == walk::WalkPhase::kSingleSupport
                       ? (last_.support_foot == walk::Foot::kLeft ? 0 : 1)
                       : -1;
  t.step_count = last_.step_count;
  t.com_ref = last_.com_ref_W;
  t.com_est = last_.com_est_W;
  t.zmp_ref = last_.zmp_ref_W;
  t.zmp_meas = last_.zmp_meas_W;
  t.left_foot = last_.left_foot_W;
  t.right_foot = last_.right_foot_W;
  t.next_foothold = last_.next_foothold_W;
  t.fault = last_.fault;
}

}  // namespace naowalk::loop
