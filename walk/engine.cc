#include "walk/engine.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace naowalk::walk {
namespace {

// Integrator anti-windup bounds (m s, rad s) and torso-acceleration correction bound (rad/s^2).
constexpr double kIntegratorLimitX = 0.05;
constexpr double kIntegratorLimitTheta = 0.2;
constexpr double kMaxThetaddotCorrection = 50.0;
// Foot force below which a foot does not count for the measured ZMP (N).
constexpr double kContactForceN = 1.0;
// Arm posture: hanging arms slightly abducted.
constexpr double kShoulderRollRad = 0.1;

using geometry::Pose2d;
using geometry::WrapAngle;

double MeanAngle(double a, double b) { return WrapAngle(a + 0.5 * WrapAngle(b - a)); }
int FootIndex(Foot f) { return f == Foot::kLeft ? 0 : 1; }
Eigen::Vector2d Position(const Pose2d& p) { return {p.x_m, p.y_m}; }

Eigen::Matrix3d Rz(double a) { return AxisRotation(Eigen::Vector3d::UnitZ(), a); }

FootstepLimits LimitsFrom(const WalkParams& p) {
  FootstepLimits l;
  l.min_step_x_m = p.min_step_x_m;
  l.max_step_x_m = p.max_step_x_m;
  l.max_step_y_m = p.max_step_y_m;
  l.max_step_theta_rad = p.max_step_theta_rad;
  l.foot_separation_m = p.foot_separation_m;
  l.min_foot_separation_m = p.min_foot_separation_m;
  l.max_foot_separation_m = p.max_foot_separation_m;
  l.ramp_x_m = p.ramp_step_x_m;
  l.ramp_y_m = p.ramp_step_y_m;
  l.ramp_theta_rad = p.ramp_step_theta_rad;
  return l;
}

const WalkParams& Validated(const WalkParams& p) {
  p.Validate();
  return p;
}

KalmanFilter MakeKalman(const WalkParams& p) {
  const Eigen::Vector4d w(p.kf_process_x_m, p.kf_process_xdot_mps, p.kf_process_theta_rad, p.kf_process_thetadot_radps);
  const Eigen::Vector2d v(p.kf_meas_x_m, p.kf_meas_theta_rad);
  const Eigen::Matrix4d W = w.cwiseAbs2().asDiagonal();
  return KalmanFilter(W, v.cwiseAbs2().asDiagonal(), Eigen::Vector4d::Zero(), W * 10.0);
}

bool Finite(const EngineInput& in) {
  for (double v : in.q_measured) {
    if (!std::isfinite(v)) return false;
  }
  if (!in.gyro_T.allFinite() || !in.accel_T.allFinite()) return false;
  for (const FootContact& f : in.feet) {
    if (!std::isfinite(f.force_z_n) || !f.cop_F.allFinite()) return false;
  }
  return true;
}

bool Finite(const JointVector& q) {
  for (double v : q) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

double HipHeightOffset(const LegGeometry& g) { return g.p_T_hip.z(); }

}  // namespace

WalkEngine::WalkEngine(const WalkParams& params, const LegGeometry& geometry)
    : params_(Validated(params)),
      geometry_(geometry),
      model_(TwoMassFromGeometry(geometry)),
      planner_(LimitsFrom(params)),
      machine_(PhaseDurations{params.t_init_s, params.t_ss_s, params.t_ds_s}),
      kf_{MakeKalman(params), MakeKalman(params)} {
  if (geometry.robot_type != params.robot_type) {
    throw std::invalid_argument("WalkEngine: geometry.robot_type: expected " + std::to_string(params.robot_type) +
                                " (params.robot_type), got " + std::to_string(geometry.robot_type));
  }
  hip_mid_T_ = Eigen::Vector3d(geometry.p_T_hip.x(), 0.0, geometry.p_T_hip.z());
  const double alpha = model_.alpha();
  lean_c_ = alpha * model_.l_m / (1.0 + alpha);
  // LQR designed once at the nominal lower-body height (zddot = 0); the model used for the
  // one-tick prediction is re-discretised every tick as z_c(t) varies.
  const double z_c_nominal = params_.z0_torso_m + HipHeightOffset(geometry_);
  const LipmContinuous nominal = MakeLipm(model_, z_c_nominal, 0.0);
  omega_plan_ = std::sqrt(nominal.mu);
  const AugmentedModel aug = AugmentWithIntegrator(DiscretizeZoh(nominal, kTickS), kTickS);
  Vector6d q;
  q << params_.lqr_q_x, params_.lqr_q_xdot, params_.lqr_q_theta, params_.lqr_q_thetadot, params_.lqr_q_int_x,
      params_.lqr_q_int_theta;
  const Eigen::Vector2d r(params_.lqr_r_zmp, params_.lqr_r_thetaddot);
  try {
    lqr_ = SolveDiscreteLqr(aug.A, aug.B, q.asDiagonal(), r.asDiagonal());
  } catch (const std::invalid_argument& e) {  // the weights are walk parameters
    throw InvalidWalkParams(std::string("walk params: lqr_q_*, lqr_r_*: ") + e.what());
  }
  Reset();
}

void WalkEngine::Reset() {
  machine_.Reset();
  const double half = 0.5 * params_.foot_separation_m;
  feet_W_[0] = Pose2d{0.0, half, 0.0};
  feet_W_[1] = Pose2d{0.0, -half, 0.0};
  support_ = Foot::kRight;
  first_support_ = Foot::kRight;
  next_foothold_ = Footstep{Foot::kLeft, feet_W_[0]};
  swing_ = SwingTrajectory{feet_W_[0], feet_W_[0], params_.z_swing_m, params_.t_ss_s};
  step_applied_.setZero();
  closing_step_ = false;
  step_count_ = 0;
  chi_.setZero();
  chi_init_start_.setZero();
  zmp_f_i_.setZero();
  zmp_f_next_.setZero();
  roll_est_ = 0.0;
  pitch_est_ = 0.0;
  tilt_initialized_ = false;
  step_x_scale_ = 0.0;
  prev_torso_yaw_ = 0.0;
  yaw_est_ = 0.0;
  heading_target_ = 0.0;
  zmp_meas_.setZero();
  for (int i = 0; i < 2; ++i) x_i_[i].setZero();
  cp_error_.setZero();

  const Reference ref = ComputeReference();
  prev_model_ = DiscretizeZoh(MakeLipm(model_, ref.z_c_m, ref.zddot_c_mps2), kTickS);
  for (int i = 0; i < 2; ++i) {
    x_cmd_[i] = ref.x_des[i];
    prev_x_des_[i] = ref.x_des[i];
    prev_u_ref_[i] = ref.u_ref[i];
    kf_[i].Reset(ref.x_des[i], Eigen::Vector4d(params_.kf_process_x_m, params_.kf_process_xdot_mps,
                                               params_.kf_process_theta_rad, params_.kf_process_thetadot_radps)
                                       .cwiseAbs2()
                                       .asDiagonal() *
                                   10.0);
  }
  bool clamped = false;
  stand_q_ = SolvePose(x_cmd_, ref, &clamped);
  last_q_ = stand_q_;
  last_out_ = EngineOutput{};
  last_out_.q_target = stand_q_;
  FillOutput(ref, &last_out_);
  last_out_.ik_clamped = clamped;
}

WalkEngine::Reference WalkEngine::ComputeReference() const {
  Reference ref;
  const WalkPhase phase = machine_.phase();
  const double t = machine_.phase_time_s();
  const bool stepping = phase == WalkPhase::kSingleSupport || phase == WalkPhase::kDoubleSupport;
  const double t_step = params_.t_ss_s + params_.t_ds_s;
  const SinusoidSample sin = GlobalSinusoid(stepping ? t : 0.0, t_step, params_.t_ss_s, params_.z0_torso_m,
                                            params_.a_z_m, params_.ti_to_rad, params_.a_to_rad);
  ref.z_c_m = sin.z_c_m + HipHeightOffset(geometry_);
  ref.zddot_c_mps2 = sin.zddot_c_mps2;

  // Feet and torso yaw.
  for (int i = 0; i < 2; ++i) {
    ref.feet[i] = Eigen::Vector4d(feet_W_[i].x_m, feet_W_[i].y_m, 0.0, feet_W_[i].yaw_rad);
  }
  if (stepping) {
    ref.feet[FootIndex(Other(support_))] = swing_.Eval(t);
  }
  ref.torso_yaw_rad = MeanAngle(ref.feet[0][3], ref.feet[1][3]);

  // Planned effective COM chi (position, velocity, acceleration) and ZMP, per plane.
  const Eigen::Vector2d mid = 0.5 * (Position(feet_W_[0]) + Position(feet_W_[1]));
  Sample1d chi[2];
  switch (phase) {
    case WalkPhase::kIdle:
      for (int i = 0; i < 2; ++i) chi[i] = Sample1d{mid[i], 0.0, 0.0};
      ref.zmp_W = mid;
      break;
    case WalkPhase::kInitialize: {
      // Smooth cosine shift toward the first support foot, ZMP from the LIPM (p = x - a/w^2).
      const Eigen::Vector2d target =
          mid + params_.init_com_shift * (Position(feet_W_[FootIndex(first_support_)]) - mid);
      const double s = std::clamp(t / params_.t_init_s, 0.0, 1.0);
      const double w = M_PI / params_.t_init_s;
      for (int i = 0; i < 2; ++i) {
        const double d = target[i] - chi_init_start_[i];
        chi[i].x = chi_init_start_[i] + d * 0.5 * (1.0 - std::cos(M_PI * s));
        chi[i].v = s < 1.0 ? d * 0.5 * w * std::sin(M_PI * s) : 0.0;
        chi[i].a = s < 1.0 ? d * 0.5 * w * w * std::cos(M_PI * s) : 0.0;
        ref.zmp_W[i] = chi[i].x - chi[i].a / (omega_plan_ * omega_plan_);
      }
      break;
    }
    case WalkPhase::kSingleSupport:
    case WalkPhase::kDoubleSupport: {
      ref.zmp_W = ZmpReference(zmp_f_i_, zmp_f_next_, t, params_.t_ss_s, params_.t_ds_s);
      for (int i = 0; i < 2; ++i) {
        if (t < params_.t_ss_s || params_.t_ds_s <= 0.0) {
          chi[i] = com_plan_[i].Eval(std::min(t, params_.t_ss_s));
        } else {
          // Double support: exact LIPM continuation under the moving ZMP of eq:zmpEquation.
          const Sample1d end = com_plan_[i].Eval(params_.t_ss_s);
          const double rdot = (zmp_f_next_[i] - zmp_f_i_[i]) / params_.t_ds_s;
          chi[i] = LipmRampContinuation(end.x, end.v, zmp_f_i_[i], rdot, omega_plan_, t - params_.t_ss_s);
        }
      }
      break;
    }
  }

  // Torso lean per plane: theta_W = (cos yaw, sin yaw) * pitch; roll reference is 0.
  const Eigen::Vector2d heading(std::cos(ref.torso_yaw_rad), std::sin(ref.torso_yaw_rad));
  const double alpha = model_.alpha();
  // The upper-body COM sits lean_offset in front of the hip line at zero pitch; its effect
  // on the ZMP equals a shift of alpha/(1+alpha) lean_offset along the heading.
  const Eigen::Vector2d offset_W = alpha / (1.0 + alpha) * model_.lean_offset_m * heading;
  for (int i = 0; i < 2; ++i) {
    const double th = heading[i] * sin.pitch_rad;
    const double thd = heading[i] * sin.pitchdot_radps;
    const double thdd = heading[i] * sin.pitchddot_radps2;
    // chi = x_c + alpha l/(1+alpha) theta + offset, the quantity eq:lipm_new moves like a LIPM.
    ref.x_des[i] = Eigen::Vector4d(chi[i].x - lean_c_ * th - offset_W[i], chi[i].v - lean_c_ * thd, th, thd);
    ref.u_ref[i] = Eigen::Vector2d(ref.zmp_W[i] - offset_W[i], thdd);
    ref.chi[i] = chi[i].x;
  }
  ref.arm_offset_rad = 0.0;
  if (stepping) {
    const double k = support_ == Foot::kLeft ? 1.0 : -1.0;
    ref.arm_offset_rad = params_.arm_swing_rad * sin.arm_phase * k * step_x_scale_;
  }
  return ref;
}

void WalkEngine::StartStep(bool first_step, const WalkCommand& command) {
  const Eigen::Vector3d target = planner_.Target(command);
  if (first_step) {
    support_ = first_support_;
  } else {
    feet_W_[FootIndex(Other(support_))] = next_foothold_.pose_W;
    support_ = Other(support_);
  }
  step_applied_ = planner_.Ramp(step_applied_, target);
  closing_step_ = !command.walk && step_applied_.cwiseAbs().maxCoeff() < 1e-12;
  if (closing_step_) step_applied_.setZero();
  // Heading hold: the ramped command turns the target heading; the step turns back a share of
  // the measured yaw error on top of it.
  heading_target_ += step_applied_.z();
  Eigen::Vector3d step = step_applied_;
  if (params_.heading_gain > 0.0 && !closing_step_) {
    const double correction = -params_.heading_gain * WrapAngle(yaw_est_ - heading_target_);
    step.z() = std::clamp(step.z() + correction, -params_.max_step_theta_rad, params_.max_step_theta_rad);
  }
  const Foot swing = Other(support_);
  next_foothold_ = planner_.Plan(support_, feet_W_[FootIndex(support_)], step);
  if (params_.footstep_cp_gain > 0.0 && !first_step && !closing_step_) MoveFootholdByCapturePoint();
  swing_ = SwingTrajectory{feet_W_[FootIndex(swing)], next_foothold_.pose_W, params_.z_swing_m, params_.t_ss_s};
  zmp_f_i_ = Position(feet_W_[FootIndex(support_)]);
  zmp_f_next_ = Position(next_foothold_.pose_W);
  // eq:com_traj_x0xf from the current chi to x_f = (f_i + f_{i+1}) / 2 over single support.
  for (int i = 0; i < 2; ++i) {
    com_plan_[i] =
        ComPlan1d{zmp_f_i_[i], chi_[i], 0.5 * (zmp_f_i_[i] + zmp_f_next_[i]), 0.0, params_.t_ss_s, omega_plan_};
  }
  ++step_count_;
  step_x_scale_ = params_.max_step_x_m > 0.0 ? std::clamp(step_applied_.x() / params_.max_step_x_m, -1.0, 1.0) : 0.0;
}

// The foothold moved along the capture-point error, per axis at most max_footstep_cp_m, and
// never closer to the support foot sideways than the smallest foot separation (feet never cross).
void WalkEngine::MoveFootholdByCapturePoint() {
  const double limit = params_.max_footstep_cp_m;
  const Eigen::Vector2d move = (params_.footstep_cp_gain * cp_error_).cwiseMax(-limit).cwiseMin(limit);
  const Pose2d& support = feet_W_[FootIndex(support_)];
  Pose2d& foothold = next_foothold_.pose_W;
  const double c = std::cos(support.yaw_rad), s = std::sin(support.yaw_rad);
  // The moved foothold in the support foot's frame: its lateral side keeps the separation.
  double fx = c * (foothold.x_m + move.x() - support.x_m) + s * (foothold.y_m + move.y() - support.y_m);
  double fy = -s * (foothold.x_m + move.x() - support.x_m) + c * (foothold.y_m + move.y() - support.y_m);
  const double side = support_ == Foot::kLeft ? -1.0 : 1.0;  // the swing foot's side
  fy = side * std::clamp(side * fy, params_.min_foot_separation_m, params_.max_foot_separation_m);
  foothold.x_m = support.x_m + c * fx - s * fy;
  foothold.y_m = support.y_m + s * fx + c * fy;
}

Eigen::Vector2d WalkEngine::MeasuredPelvis(const EngineInput& in) const {
  const Eigen::Matrix3d R_WT = Rz(prev_torso_yaw_) * AxisRotation(Eigen::Vector3d::UnitY(), pitch_est_) *
                               AxisRotation(Eigen::Vector3d::UnitX(), roll_est_);
  const bool single = machine_.phase() == WalkPhase::kSingleSupport;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int n = 0;
  for (Foot f : {Foot::kLeft, Foot::kRight}) {
    if (single && f != support_) continue;
    const int j0 = FirstLegJoint(f);
    LegAngles q;
    for (int j = 0; j < 6; ++j) q[j] = in.q_measured[j0 + j];
    const Pose3 sole = LegForwardKinematics(geometry_, f, q);
    const Eigen::Vector3d d = R_WT * (hip_mid_T_ - sole.p);
    sum += Position(feet_W_[FootIndex(f)]) + d.head<2>();
    ++n;
  }
  return sum / n;
}

JointVector WalkEngine::SolvePose(const std::array<Eigen::Vector4d, 2>& x_cmd, const Reference& ref,
                                  bool* clamped) const {
  const double yaw = ref.torso_yaw_rad;
  const Eigen::Vector2d lean_W(x_cmd[0][2], x_cmd[1][2]);
  const double pitch = std::cos(yaw) * lean_W.x() + std::sin(yaw) * lean_W.y();
  const double roll = -(-std::sin(yaw) * lean_W.x() + std::cos(yaw) * lean_W.y());
  const Eigen::Matrix3d R_WT =
      Rz(yaw) * AxisRotation(Eigen::Vector3d::UnitY(), pitch) * AxisRotation(Eigen::Vector3d::UnitX(), roll);
  const Eigen::Vector3d pelvis_W(x_cmd[0][0], x_cmd[1][0], ref.z_c_m);
  const Eigen::Vector3d p_WT = pelvis_W - R_WT * hip_mid_T_;
  JointVector q{};
  *clamped = false;
  for (Foot f : {Foot::kLeft, Foot::kRight}) {
    const Eigen::Vector4d& foot = ref.feet[FootIndex(f)];
    Pose3 sole_T;
    sole_T.p = R_WT.transpose() * (foot.head<3>() - p_WT);
    sole_T.R = R_WT.transpose() * Rz(foot[3]);
    const LegIkResult ik = LegInverseKinematics(geometry_, f, sole_T);
    if (ik.clamped || !ik.reachable) *clamped = true;
    const int j0 = FirstLegJoint(f);
    for (int j = 0; j < 6; ++j) q[j0 + j] = ik.q[j];
  }
  // Arms hang (ShoulderPitch pi/2) and swing opposite to the legs: the left arm goes forward
  // (smaller ShoulderPitch) while the right leg swings forward.
  q[Index(Joint::kLShoulderPitch)] = M_PI / 2 - ref.arm_offset_rad;
  q[Index(Joint::kRShoulderPitch)] = M_PI / 2 + ref.arm_offset_rad;
  q[Index(Joint::kLShoulderRoll)] = kShoulderRollRad;
  q[Index(Joint::kRShoulderRoll)] = -kShoulderRollRad;
  return q;
}

void WalkEngine::FillOutput(const Reference& ref, EngineOutput* out) const {
  out->phase = machine_.phase();
  out->support_foot = support_;
  out->phase_time_s = machine_.phase_time_s();
  out->step_count = step_count_;
  out->pelvis_ref_W = Eigen::Vector3d(ref.x_des[0][0], ref.x_des[1][0], ref.z_c_m);
  out->pelvis_est_W = Eigen::Vector3d(kf_[0].x()[0], kf_[1].x()[0], ref.z_c_m);
  out->zmp_ref_W = ref.zmp_W;
  out->zmp_meas_W = zmp_meas_;
  out->left_foot_W = Pose2d{ref.feet[0][0], ref.feet[0][1], ref.feet[0][3]};
  out->right_foot_W = Pose2d{ref.feet[1][0], ref.feet[1][1], ref.feet[1][3]};
  out->next_foothold_W = next_foothold_.pose_W;
}

EngineOutput WalkEngine::Tick(const EngineInput& in) {
  if (!in.sensors_valid || !Finite(in)) {
    EngineOutput out = last_out_;
    out.q_target = last_q_;
    out.fault = true;
    return out;
  }

  // Torso roll/pitch: complementary filter of the gyro rate and the accelerometer's gravity.
  const double a = params_.tilt_filter_tau_s / (params_.tilt_filter_tau_s + kTickS);
  const double g_norm = in.accel_T.norm();
  const double pitch_gyro = pitch_est_ + in.gyro_T.y() * kTickS;
  const double roll_gyro = roll_est_ + in.gyro_T.x() * kTickS;
  if (g_norm > 0.5 * kGravity && g_norm < 2.0 * kGravity) {
    const double pitch_acc = std::atan2(-in.accel_T.x(), std::hypot(in.accel_T.y(), in.accel_T.z()));
    const double roll_acc = std::atan2(in.accel_T.y(), in.accel_T.z());
    // The first valid reading initialises the filter (no start-up transient).
    const double blend = tilt_initialized_ ? a : 0.0;
    pitch_est_ = blend * pitch_gyro + (1.0 - blend) * pitch_acc;
    roll_est_ = blend * roll_gyro + (1.0 - blend) * roll_acc;
    tilt_initialized_ = true;
  } else {
    pitch_est_ = pitch_gyro;
    roll_est_ = roll_gyro;
  }

  // Torso yaw from the gyro: yawdot = (sin(roll) w_y + cos(roll) w_z) / cos(pitch).
  yaw_est_ += kTickS * (std::sin(roll_est_) * in.gyro_T.y() + std::cos(roll_est_) * in.gyro_T.z()) /
              std::max(std::cos(pitch_est_), 0.1);

  // Measured ZMP: force-weighted COP of the feet in contact, at their planned poses.
  {
    double f_sum = 0.0;
    Eigen::Vector2d p_sum = Eigen::Vector2d::Zero();
    for (int i = 0; i < 2; ++i) {
      const FootContact& c = in.feet[i];
      if (!c.in_contact || c.force_z_n < kContactForceN) continue;
      const Pose2d& foot_W = i == 0 ? last_out_.left_foot_W : last_out_.right_foot_W;
      const Pose2d cop = Compose(foot_W, Pose2d{c.cop_F.x(), c.cop_F.y(), 0.0});
      p_sum += c.force_z_n * Position(cop);
      f_sum += c.force_z_n;
    }
    if (f_sum > 0.0) zmp_meas_ = p_sum / f_sum;
  }

  // LQG on the state of the previous tick: Kalman update with y = [x_c, theta], then
  // u = u_ref - K [x_hat - x_des; x_i] and the one-tick model prediction.
  const Eigen::Vector2d pelvis = MeasuredPelvis(in);
  const Eigen::Vector2d lean_meas = Rz(prev_torso_yaw_).topLeftCorner<2, 2>() * Eigen::Vector2d(pitch_est_, -roll_est_);
  std::array<Eigen::Vector4d, 2> x_pred;
  const Eigen::Vector2d u_fb_limit(params_.max_zmp_correction_m, kMaxThetaddotCorrection);
  for (int i = 0; i < 2; ++i) {
    kf_[i].Update(Eigen::Vector2d(pelvis[i], lean_meas[i]));
    const Eigen::Vector4d e = kf_[i].x() - prev_x_des_[i];
    cp_error_[i] = e[0] + e[1] / omega_plan_;
    if (params_.feedback_gain > 0.0) {
      x_i_[i] += kTickS * MeasurementC() * e;
      x_i_[i][0] = std::clamp(x_i_[i][0], -kIntegratorLimitX, kIntegratorLimitX);
      x_i_[i][1] = std::clamp(x_i_[i][1], -kIntegratorLimitTheta, kIntegratorLimitTheta);
    }
    Vector6d z;
    z << e, x_i_[i];
    Eigen::Vector2d u_fb = -lqr_.K * z;
    u_fb = u_fb.cwiseMax(-u_fb_limit).cwiseMin(u_fb_limit);
    const Eigen::Vector2d u = prev_u_ref_[i] + u_fb;
    x_pred[i] = prev_model_.A * kf_[i].x() + prev_model_.B * u;
  }

  // Advance the state machine and start steps.
  const PhaseUpdate up = machine_.Advance(kTickS, PhaseInputs{in.command.walk, closing_step_});
  if (up.transitioned) {
    switch (up.trigger) {
      case WalkTrigger::kWalkCommand:
        first_support_ = Other(planner_.FirstSwingFoot(planner_.Target(in.command)));
        chi_init_start_ = chi_;
        break;
      case WalkTrigger::kClosingStepDone:
        feet_W_[FootIndex(Other(support_))] = next_foothold_.pose_W;
        step_applied_.setZero();
        closing_step_ = false;
        break;
      default: break;
    }
  }
  if (up.step_started) {
    StartStep(up.trigger == WalkTrigger::kInitTimer, in.command);
  }

  // References at the new time, commanded state, Kalman prior for the next tick.
  const Reference ref = ComputeReference();
  const LipmDiscrete model = DiscretizeZoh(MakeLipm(model_, ref.z_c_m, ref.zddot_c_mps2), kTickS);
  for (int i = 0; i < 2; ++i) {
    x_cmd_[i] = ref.x_des[i] + params_.feedback_gain * (x_pred[i] - ref.x_des[i]);
    if (!x_cmd_[i].allFinite()) x_cmd_[i] = ref.x_des[i];
    kf_[i].PredictWithMean(prev_model_, x_cmd_[i]);
    if (!kf_[i].x().allFinite() || !kf_[i].P().allFinite()) {
      kf_[i] = MakeKalman(params_);
      kf_[i].Reset(x_cmd_[i], Eigen::Matrix4d::Identity() * 1e-4);
      x_i_[i].setZero();
    }
    prev_x_des_[i] = ref.x_des[i];
    prev_u_ref_[i] = ref.u_ref[i];
    chi_[i] = ref.chi[i];
  }
  prev_model_ = model;
  prev_torso_yaw_ = ref.torso_yaw_rad;

  EngineOutput out;
  bool clamped = false;
  JointVector q = SolvePose(x_cmd_, ref, &clamped);
  if (!Finite(q)) {
    q = last_q_;
    out.fault = true;
  }
  out.q_target = q;
  out.ik_clamped = clamped;
  FillOutput(ref, &out);
  last_q_ = q;
  last_out_ = out;
  return out;
}

}  // namespace naowalk::walk
