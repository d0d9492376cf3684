#pragma once
// The walk engine: sensors in, joint targets out, every 0.02 s. It runs the paper's pipeline:
// state machine, footstep / ZMP / swing / sinusoidal / COM planners, the two-mass LIPM LQG
// (one per horizontal plane) and the leg inverse kinematics.
//
// How u reaches the joints (method.md §3 "Open"): each tick the LQG input
//   u = u_ref - K [x_hat - x_des; x_i]
// drives the discrete model one tick forward from the estimate, x_pred = A x_hat + B u; the
// commanded state is x_cmd = x_des + feedback_gain (x_pred - x_des) (feedback_gain = 0: pure
// feed-forward reference, 1: full LQG). x_cmd's lower-body position x_c is the hip midpoint
// ("pelvis") in W and theta_to the torso lean; the leg IK places the torso accordingly above
// the planned feet. The Kalman prior for the next tick is x_cmd (what the position-controlled
// robot is told to do), with covariance A P A' + W.
//
// Frames: W = the engine's odometry frame (origin at the feet midpoint at construction or
// Reset, x forward, z up, ground at z = 0); T = torso frame (walk/leg_kinematics.h).

#include <Eigen/Core>
#include <array>

#include "walk/footstep_planner.h"
#include "walk/leg_kinematics.h"
#include "walk/lipm.h"
#include "walk/lqg.h"
#include "walk/nao_joints.h"
#include "walk/planners.h"
#include "walk/state_machine.h"
#include "walk/walk_params.h"

namespace naowalk::walk {

struct FootContact {
  double force_z_n = 0.0;                           // normal force on the sole (N)
  Eigen::Vector3d cop_F = Eigen::Vector3d::Zero();  // centre of pressure in the sole frame (m)
  bool in_contact = false;
};

struct EngineInput {
  JointVector q_measured{};                          // measured joint angles (rad)
  Eigen::Vector3d gyro_T = Eigen::Vector3d::Zero();  // torso angular velocity, T (rad/s)
  // Accelerometer, T (m/s^2), includes gravity: standing upright reads (0, 0, +9.81).
  Eigen::Vector3d accel_T{0.0, 0.0, kGravity};
  std::array<FootContact, 2> feet{};  // index 0 left, 1 right
  WalkCommand command;
  bool sensors_valid = true;
};

struct EngineOutput {
  JointVector q_target{};  // joint targets (rad), always finite
  WalkPhase phase = WalkPhase::kIdle;
  Foot support_foot = Foot::kLeft;
  double phase_time_s = 0.0;
  int step_count = 0;
  // Lower-body point (hip midpoint, x_c of the model) reference and Kalman estimate in W (m);
  // z is the planned hip height.
  Eigen::Vector3d pelvis_ref_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d pelvis_est_W = Eigen::Vector3d::Zero();
  Eigen::Vector2d zmp_ref_W = Eigen::Vector2d::Zero();
  // Force-weighted centre of pressure of the feet in contact (planned foot poses); the last
  // value is held while no foot reports contact.
  Eigen::Vector2d zmp_meas_W = Eigen::Vector2d::Zero();
  // Planned sole poses in W: each foot now (the swing foot on its trajectory) and the swing
  // foot's target.
  geometry::Pose2d left_foot_W;
  geometry::Pose2d right_foot_W;
  geometry::Pose2d next_foothold_W;
  bool ik_clamped = false;  // a leg hit a joint limit or its target was unreachable
  bool fault = false;       // the input was invalid; q_target holds the last good targets
};

class WalkEngine {
 public:
  // Validates the parameters and designs the LQR: throws InvalidWalkParams for a set it cannot
  // walk (e.g. "walk params: t_ss_s: ...", or LQR weights without a stabilising gain), and
  // std::invalid_argument if geometry.robot_type differs from params.robot_type.
  WalkEngine(const WalkParams& params, const LegGeometry& geometry);

  // One 0.02 s control tick. Never throws; no heap allocation.
  EngineOutput Tick(const EngineInput& input);
  // Back to Idle with the feet side by side around a fresh W origin.
  void Reset();

  const WalkParams& params() const { return params_; }
  const LqrGains& lqr() const { return lqr_; }
  // The standing (Idle) joint targets.
  const JointVector& stand_pose() const { return stand_q_; }

 private:
  struct Reference {
    std::array<Eigen::Vector4d, 2> x_des;  // per plane [x_c, xdot_c, theta, thetadot]
    std::array<Eigen::Vector2d, 2> u_ref;  // per plane [p, thetaddot]
    Eigen::Vector2d zmp_W;
    double z_c_m;
    double zddot_c_mps2;
    double torso_yaw_rad;
    std::array<Eigen::Vector4d, 2> feet;  // (x, y, z, yaw) of each sole in W
    double arm_offset_rad;
    Eigen::Vector2d chi;  // planned effective COM (eq:com_traj_x0xf variable), W
  };

  void StartStep(bool first_step, const WalkCommand& command);
  void MoveFootholdByCapturePoint();
  Reference ComputeReference() const;
  Eigen::Vector2d MeasuredPelvis(const EngineInput& input) const;
  JointVector SolvePose(const std::array<Eigen::Vector4d, 2>& x_cmd, const Reference& ref, bool* clamped) const;
  void FillOutput(const Reference& ref, EngineOutput* out) const;

  WalkParams params_;
  LegGeometry geometry_;
  TwoMassModel model_;
  FootstepPlanner planner_;
  WalkStateMachine machine_;
  LqrGains lqr_;
  double omega_plan_;  // sqrt(mu) at the nominal height (1/s), used by eq:com_traj_x0xf
  double lean_c_;      // alpha l / (1 + alpha) (m)
  Eigen::Vector3d hip_mid_T_;
  JointVector stand_q_{};

  // Mutable walking state (reset by Reset()).
  std::array<KalmanFilter, 2> kf_;
  std::array<Eigen::Vector2d, 2> x_i_;
  std::array<Eigen::Vector4d, 2> x_cmd_;
  std::array<Eigen::Vector4d, 2> prev_x_des_;
  std::array<Eigen::Vector2d, 2> prev_u_ref_;
  Eigen::Vector2d cp_error_ = Eigen::Vector2d::Zero();  // estimated minus reference capture point, W (m)
  LipmDiscrete prev_model_;
  std::array<geometry::Pose2d, 2> feet_W_;  // planned sole pose of each foot on the ground
  Foot support_ = Foot::kRight;
  Foot first_support_ = Foot::kRight;
  Footstep next_foothold_;
  SwingTrajectory swing_;
  Eigen::Vector3d step_applied_ = Eigen::Vector3d::Zero();
  bool closing_step_ = false;
  int step_count_ = 0;
  std::array<ComPlan1d, 2> com_plan_;
  Eigen::Vector2d zmp_f_i_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d zmp_f_next_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d chi_ = Eigen::Vector2d::Zero();  // planned chi (see engine.cc), W
  Eigen::Vector2d chi_init_start_ = Eigen::Vector2d::Zero();
  double roll_est_ = 0.0, pitch_est_ = 0.0;
  bool tilt_initialized_ = false;
  JointVector last_q_{};
  Eigen::Vector2d zmp_meas_ = Eigen::Vector2d::Zero();
  double step_x_scale_ = 0.0;  // arm swing scale, current step_x / max_step_x
  double prev_torso_yaw_ = 0.0;
  double yaw_est_ = 0.0;         // torso yaw integrated from the gyro since Reset (rad)
  double heading_target_ = 0.0;  // commanded turns summed since Reset (rad)
  EngineOutput last_out_;
};

}  // namespace naowalk::walk
