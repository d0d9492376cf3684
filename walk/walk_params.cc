#include "walk/walk_params.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "walk/leg_kinematics.h"

namespace naowalk::walk {
namespace {

using P = WalkParams;

std::vector<ParamField> MakeFields() {
  // clang-format off
  return {
    // Steps: the straight leg's reach. At the shipped torso heights (type 0, z0_torso_m 0.35:
    // hip pitch 0.185 m above the ankle pitch, 0.22 m of thigh and shank) a foot reaches
    // 0.12 m ahead of or behind the hip, so a step (feet +-step/2 about the pelvis) up to
    // 0.24 m; beyond it the leg IK clamps. Longer legs (types 1, 3) and lower torsos reach more.
    {"step_x_m", &P::step_x_m, nullptr, -0.25, 0.25, "m", "forward step per step", true},
    {"step_y_m", &P::step_y_m, nullptr, -0.08, 0.08, "m", "sideways step per step, + left", true},
    {"step_theta_rad", &P::step_theta_rad, nullptr, -0.6, 0.6, "rad", "turn per step, + left", true},
    // The knee's flexion: fully bent (130 deg) it leaves 0.095 m from hip to ankle, so at
    // z0_torso_m 0.35 a foot lifts at most 0.09 m; the IK clamps beyond.
    {"z_swing_m", &P::z_swing_m, nullptr, 0.0, 0.1, "m", "swing apex height", true},
    // Two 0.02 s control ticks: one that lifts the foot and one that sets it down (the phase
    // machine advances per tick; what stops shorter useful swings is measured in the README).
    {"t_ss_s", &P::t_ss_s, nullptr, 0.04, 1.0, "s", "single-support duration", true},
    {"ti_to_rad", &P::ti_to_rad, nullptr, -0.2, 0.35, "rad", "constant torso inclination", true},
    {"a_z_m", &P::a_z_m, nullptr, 0.0, 0.02, "m", "COM height oscillation amplitude", true},
    {"a_to_rad", &P::a_to_rad, nullptr, 0.0, 0.15, "rad", "torso pitch oscillation amplitude", true},
    {"t_ds_s", &P::t_ds_s, nullptr, 0.0, 0.5, "s", "double-support duration", false},
    {"z0_torso_m", &P::z0_torso_m, nullptr, 0.28, 0.42, "m", "torso height while walking", false},
    {"foot_separation_m", &P::foot_separation_m, nullptr, 0.09, 0.2, "m", "standing sole distance", false},
    {"arm_swing_rad", &P::arm_swing_rad, nullptr, 0.0, 0.8, "rad", "arm swing amplitude", false},
    {"t_init_s", &P::t_init_s, nullptr, 0.02, 2.0, "s", "Initialize phase duration", false},
    {"init_com_shift", &P::init_com_shift, nullptr, 0.0, 1.0, "1", "Initialize COM shift fraction", false},
    {"max_step_x_m", &P::max_step_x_m, nullptr, 0.0, 0.25, "m", "largest forward step", false},
    {"min_step_x_m", &P::min_step_x_m, nullptr, -0.25, 0.0, "m", "largest backward step", false},
    {"max_step_y_m", &P::max_step_y_m, nullptr, 0.0, 0.1, "m", "largest sideways step", false},
    {"max_step_theta_rad", &P::max_step_theta_rad, nullptr, 0.0, 0.8, "rad", "largest turn per step", false},
    {"min_foot_separation_m", &P::min_foot_separation_m, nullptr, 0.08, 0.15, "m", "smallest sole distance", false},
    {"max_foot_separation_m", &P::max_foot_separation_m, nullptr, 0.1, 0.3, "m", "largest sole distance", false},
    {"ramp_step_x_m", &P::ramp_step_x_m, nullptr, 0.001, 0.1, "m", "per-step change of step_x", false},
    {"ramp_step_y_m", &P::ramp_step_y_m, nullptr, 0.001, 0.1, "m", "per-step change of step_y", false},
    {"ramp_step_theta_rad", &P::ramp_step_theta_rad, nullptr, 0.005, 0.8, "rad", "per-step change of step_theta", false},
    {"lqr_q_x", &P::lqr_q_x, nullptr, 0.0, 1e6, "1/m^2", "LQR position weight", false},
    {"lqr_q_xdot", &P::lqr_q_xdot, nullptr, 0.0, 1e6, "s^2/m^2", "LQR velocity weight", false},
    {"lqr_q_theta", &P::lqr_q_theta, nullptr, 0.0, 1e6, "1/rad^2", "LQR torso-angle weight", false},
    {"lqr_q_thetadot", &P::lqr_q_thetadot, nullptr, 0.0, 1e6, "s^2/rad^2", "LQR torso-rate weight", false},
    {"lqr_q_int_x", &P::lqr_q_int_x, nullptr, 0.0, 1e6, "1/(m s)^2", "LQR integral position weight", false},
    {"lqr_q_int_theta", &P::lqr_q_int_theta, nullptr, 0.0, 1e6, "1/(rad s)^2", "LQR integral angle weight", false},
    {"lqr_r_zmp", &P::lqr_r_zmp, nullptr, 1e-6, 1e6, "1/m^2", "LQR ZMP effort weight", false},
    {"lqr_r_thetaddot", &P::lqr_r_thetaddot, nullptr, 1e-8, 1e6, "s^4/rad^2", "LQR torso-acceleration effort weight", false},
    {"kf_process_x_m", &P::kf_process_x_m, nullptr, 1e-7, 0.1, "m", "KF process std, x_c", false},
    {"kf_process_xdot_mps", &P::kf_process_xdot_mps, nullptr, 1e-7, 1.0, "m/s", "KF process std, xdot_c", false},
    {"kf_process_theta_rad", &P::kf_process_theta_rad, nullptr, 1e-7, 0.1, "rad", "KF process std, theta", false},
    {"kf_process_thetadot_radps", &P::kf_process_thetadot_radps, nullptr, 1e-7, 1.0, "rad/s", "KF process std, thetadot", false},
    {"kf_meas_x_m", &P::kf_meas_x_m, nullptr, 1e-6, 0.1, "m", "KF measurement std, x_c", false},
    {"kf_meas_theta_rad", &P::kf_meas_theta_rad, nullptr, 1e-6, 0.5, "rad", "KF measurement std, theta", false},
    {"feedback_gain", &P::feedback_gain, nullptr, 0.0, 1.0, "1", "share of LQG correction applied", false},
    {"max_zmp_correction_m", &P::max_zmp_correction_m, nullptr, 0.0, 0.1, "m", "largest LQR ZMP correction", false},
    {"tilt_filter_tau_s", &P::tilt_filter_tau_s, nullptr, 0.02, 5.0, "s", "tilt complementary filter time constant", false},
    {"heading_gain", &P::heading_gain, nullptr, 0.0, 1.0, "1", "share of the heading error turned back per step", false},
    {"footstep_cp_gain", &P::footstep_cp_gain, nullptr, 0.0, 2.0, "1", "foothold move per capture-point error", false},
    {"max_footstep_cp_m", &P::max_footstep_cp_m, nullptr, 0.0, 0.1, "m", "largest capture-point foothold move", false},
    // The servo loop's stability: with latency compensation each cycle leaves (1 - kp 0.02) of
    // the error (no error at 50 /s, growing from 100 /s); without it, the one-cycle-late loop
    // oscillates from 50 /s on (checked in Validate).
    {"servo_kp_per_s", &P::servo_kp_per_s, nullptr, 0.0, 99.0, "1/s", "agent-side servo gain", false},
    {"servo_latency_compensation", nullptr, nullptr, 0.0, 1.0, "", "servo predicts the angle when the command acts", false,
     &P::servo_latency_compensation},
    {"robot_type", nullptr, &P::robot_type, 0.0, 4.0, "", "SimSpark robot type", false},
  };
  // clang-format on
}

std::string Format(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

double ParamField::Get(const WalkParams& p) const {
  if (bool_member != nullptr) return p.*bool_member ? 1.0 : 0.0;
  return member != nullptr ? p.*member : static_cast<double>(p.*int_member);
}

void ParamField::Set(WalkParams& p, double value) const {
  if (member != nullptr) {
    p.*member = value;
  } else if (bool_member != nullptr) {
    p.*bool_member = value != 0.0;
  } else {
    p.*int_member = static_cast<int>(value);
  }
}

const std::vector<ParamField>& WalkParamFields() {
  static const std::vector<ParamField> fields = MakeFields();
  return fields;
}

const std::vector<const char*>& GaParamNames() {
  static const std::vector<const char*> names = [] {
    std::vector<const char*> out;
    for (const ParamField& f : WalkParamFields()) {
      if (f.ga) out.push_back(f.name);
    }
    return out;
  }();
  return names;
}

void WalkParams::Validate() const {
  for (const ParamField& f : WalkParamFields()) {
    const double v = f.Get(*this);
    if (!std::isfinite(v) || v < f.min || v > f.max) {
      throw InvalidWalkParams(std::string("walk params: ") + f.name + ": expected a number in [" + Format(f.min) +
                              ", " + Format(f.max) + "] " + f.unit + ", got " + Format(v));
    }
  }
  if (min_foot_separation_m > foot_separation_m || foot_separation_m > max_foot_separation_m) {
    throw InvalidWalkParams(
        "walk params: foot_separation_m: expected a number in [min_foot_separation_m, "
        "max_foot_separation_m] = [" +
        Format(min_foot_separation_m) + ", " + Format(max_foot_separation_m) + "] m, got " + Format(foot_separation_m));
  }
  // Without the prediction, a command acts one cycle late: e' = e - kp dt e_(k-1) oscillates
  // unboundedly from kp dt = 1 (50 /s) on.
  if (!servo_latency_compensation && servo_kp_per_s >= 50.0)
    throw InvalidWalkParams(
        "walk params: servo_kp_per_s: expected below 50 /s without servo_latency_compensation "
        "(the one-cycle-late servo loop is unstable from there), got " +
        Format(servo_kp_per_s));
  // Leave the knee at least 1 cm short of straight at the top of the height oscillation.
  const double straight = LegGeometry::ForRobotType(robot_type).StandingHeight();
  if (z0_torso_m + a_z_m > straight - 0.01) {
    throw InvalidWalkParams("walk params: z0_torso_m: expected z0_torso_m + a_z_m <= " + Format(straight - 0.01) +
                            " m for robot_type " + std::to_string(robot_type) + ", got " + Format(z0_torso_m + a_z_m));
  }
}

bool SetParamByName(WalkParams& params, std::string_view name, double value) {
  for (const ParamField& f : WalkParamFields()) {
    if (name != f.name) continue;
    if (f.int_member != nullptr && (!std::isfinite(value) || value != std::floor(value) || std::abs(value) > 1e6)) {
      return false;
    }
    if (f.bool_member != nullptr && value != 0.0 && value != 1.0) return false;
    f.Set(params, value);
    return true;
  }
  return false;
}

std::optional<double> GetParamByName(const WalkParams& params, std::string_view name) {
  for (const ParamField& f : WalkParamFields()) {
    if (name == f.name) return f.Get(params);
  }
  return std::nullopt;
}

}  // namespace naowalk::walk
