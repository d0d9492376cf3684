#pragma once
// Tuning parameters of the walk engine. Every field carries its unit in its name and a one-line
// "why" with a safe range; the single table WalkParamFields() drives Validate(), the by-name
// accessors and any config loader, so the list of names exists only once.

#include <optional>
#include <stdexcept>
#include <string_view>
#include <vector>

namespace naowalk::walk {

// A parameter set the walk cannot use: a field out of its range, an unreachable height, gains
// the LQR design refuses (WalkParams::Validate, WalkEngine). The one error an optimiser turns
// into an invalid candidate; every other error is a fault of the run.
class InvalidWalkParams : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct WalkParams {
  // --- The paper's eight GA parameters (names fixed) ---
  // Forward step per step (m); raising it speeds the walk up. [-0.25, 0.25]: the
  // straight leg's reach (walk_params.cc)
  double step_x_m = 0.04;
  // Sideways step per step (m), positive left; led by the foot on that side. [-0.08, 0.08]
  double step_y_m = 0.0;
  // Turn per step (rad), positive left (counter-clockwise). [-0.6, 0.6]
  double step_theta_rad = 0.0;
  // Swing-foot apex height above the ground (m); higher clears bumps but costs time. [0, 0.1]:
  // the bent knee's reach
  double z_swing_m = 0.02;
  // Single-support duration T_ss (s); shorter = faster cadence, less time to balance. [0.04, 1]:
  // two control ticks
  double t_ss_s = 0.25;
  // Constant torso inclination TI_to (rad, positive leans forward). [-0.2, 0.35]
  double ti_to_rad = 0.05;
  // Amplitude A_z of the COM height oscillation (m). [0, 0.02]
  double a_z_m = 0.005;
  // Amplitude A_to of the torso pitch oscillation (rad). [0, 0.15]
  double a_to_rad = 0.01;

  // --- Gait shape ---
  // Double-support duration T_ds (s); 0 = the paper's instantaneous ZMP transfer. [0, 0.5]
  double t_ds_s = 0.0;
  // Torso-centre height z_0 above the soles while walking (m); lower = more knee bend, more
  // reach, more torque. The straight-leg height is 0.385 m (type 0). [0.28, 0.42]
  double z0_torso_m = 0.355;
  // Lateral distance between the sole centres when standing (m). [0.09, 0.2]
  double foot_separation_m = 0.11;
  // Arm swing amplitude about hanging arms (rad); counters the legs' yaw moment. [0, 0.8]
  double arm_swing_rad = 0.2;
  // Initialize phase duration (s): time to shift the COM toward the first support foot. [0.02, 2]
  double t_init_s = 0.4;
  // COM shift in Initialize, as a fraction of half the foot separation. [0, 1]
  double init_com_shift = 0.2;

  // --- Footstep limits and ramp ---
  // Largest forward step (m). [0, 0.25]
  double max_step_x_m = 0.10;
  // Largest backward step (m, negative). [-0.25, 0]
  double min_step_x_m = -0.05;
  // Largest sideways step magnitude (m). [0, 0.1]
  double max_step_y_m = 0.05;
  // Largest turn per step magnitude (rad). [0, 0.8]
  double max_step_theta_rad = 0.4;
  // Smallest lateral sole distance (m); keeps feet from crossing or colliding. [0.08, 0.15]
  double min_foot_separation_m = 0.09;
  // Largest lateral sole distance (m). [0.1, 0.3]
  double max_foot_separation_m = 0.20;
  // Per-step change limit of the forward step (m); larger = faster acceleration. [0.001, 0.1]
  double ramp_step_x_m = 0.01;
  // Per-step change limit of the sideways step (m). [0.001, 0.1]
  double ramp_step_y_m = 0.01;
  // Per-step change limit of the turn (rad). [0.005, 0.8]
  double ramp_step_theta_rad = 0.1;

  // --- LQG (one controller per plane; weights on z = [x, xdot, theta, thetadot, int x,
  // int theta], u = [p, thetaddot]) ---
  // LQR weight on the lower-body position error (1/m^2). [0, 1e6]
  double lqr_q_x = 2000.0;
  // LQR weight on its velocity error (s^2/m^2). [0, 1e6]
  double lqr_q_xdot = 20.0;
  // LQR weight on the torso-angle error (1/rad^2). [0, 1e6]
  double lqr_q_theta = 200.0;
  // LQR weight on the torso-rate error (s^2/rad^2). [0, 1e6]
  double lqr_q_thetadot = 2.0;
  // LQR weight on the integrated position error; removes steady offsets. [0, 1e6]
  double lqr_q_int_x = 500.0;
  // LQR weight on the integrated torso-angle error. [0, 1e6]
  double lqr_q_int_theta = 50.0;
  // LQR weight on the ZMP correction (1/m^2); raising it makes corrections gentler. [1e-6, 1e6]
  double lqr_r_zmp = 1.0;
  // LQR weight on the torso angular-acceleration correction (s^4/rad^2). [1e-8, 1e6]
  double lqr_r_thetaddot = 1e-3;
  // Kalman process noise std per tick on x_c (m). [1e-7, 0.1]
  double kf_process_x_m = 1e-4;
  // Kalman process noise std per tick on xdot_c (m/s). [1e-7, 1]
  double kf_process_xdot_mps = 5e-3;
  // Kalman process noise std per tick on theta_to (rad). [1e-7, 0.1]
  double kf_process_theta_rad = 1e-4;
  // Kalman process noise std per tick on thetadot_to (rad/s). [1e-7, 1]
  double kf_process_thetadot_radps = 5e-3;
  // Kalman measurement noise std of x_c from kinematics + IMU (m). [1e-6, 0.1]
  double kf_meas_x_m = 0.005;
  // Kalman measurement noise std of the torso angle from the IMU (rad). [1e-6, 0.5]
  double kf_meas_theta_rad = 0.02;
  // Share of the estimate-driven LQG correction applied (0 = pure feed-forward reference,
  // 1 = full LQG). Default 0.5: corrects tilt without injecting all sensor noise. [0, 1]
  double feedback_gain = 0.5;
  // Largest ZMP correction the LQR may add to the reference (m); bounds reaction to outliers.
  // [0, 0.1]
  double max_zmp_correction_m = 0.03;
  // Complementary-filter time constant for torso roll/pitch (s): larger trusts the gyro more.
  // [0.02, 5]
  double tilt_filter_tau_s = 0.5;
  // Heading hold, not in the paper: share of the torso's yaw error (gyro-integrated yaw minus
  // the commanded turns summed) that each step turns back; 0 = the paper's open-loop heading.
  // [0, 1]
  double heading_gain = 0.0;
  // Capture-point footsteps, not in the paper (0 = the paper's engine): at each step's start the
  // swing foot's foothold moves by this gain times the capture-point error, the Kalman
  // estimate's (x + xdot / omega) minus the reference's, in x and y, so a push or a stumble is
  // caught by where the foot lands and not by the ZMP inside the foot alone. [0, 2]
  double footstep_cp_gain = 0.0;
  // Largest such move of a foothold per axis (m). [0, 0.1]
  double max_footstep_cp_m = 0.04;

  // --- Agent-side joint servo (loop::ServoStage): joint targets to the velocities sent ---
  // Servo gain (1/s): velocity = kp (target - angle). With latency compensation each cycle
  // leaves (1 - kp 0.02) of the error: none at 50, an error that grows from 100. SimSpark acts
  // on commands one cycle late, so without compensation the loop is unstable from 50. [0, 99],
  // below 50 without compensation
  double servo_kp_per_s = 40.0;
  // Predict the angle at the moment the command acts (perceived angle + velocity in flight x
  // step) instead of using the perceived angle: removes most of SimSpark's latency. [true/false]
  bool servo_latency_compensation = true;

  // SimSpark robot type 0..4 (integer); selects the leg geometry. [0, 4]
  int robot_type = 0;

  // Throws InvalidWalkParams naming the first field out of range, e.g.
  // "walk params: t_ss_s: expected a number in [0.04, 1] s, got 0.02". Also checks that the
  // walking height is reachable for the robot type.
  void Validate() const;
};

// One row of the parameter table. Exactly one of member / int_member / bool_member is set; a
// flag reads as 0 or 1.
struct ParamField {
  const char* name;
  double WalkParams::*member;
  int WalkParams::*int_member;
  double min;
  double max;
  const char* unit;
  const char* why;
  bool ga;  // one of the paper's eight GA parameters
  bool WalkParams::*bool_member = nullptr;

  double Get(const WalkParams& p) const;
  void Set(WalkParams& p, double value) const;  // no range check (Validate does that)
};

// All fields in declaration order.
const std::vector<ParamField>& WalkParamFields();
// The paper's eight GA parameter names: step_x_m, step_y_m, step_theta_rad, z_swing_m, t_ss_s,
// ti_to_rad, a_z_m, a_to_rad.
const std::vector<const char*>& GaParamNames();

// Sets a field by name; false if the name is unknown, an integer field gets a non-integer or a
// flag gets anything but 0 or 1.
// Does not validate the range.
bool SetParamByName(WalkParams& params, std::string_view name, double value);
// Reads a field by name; nullopt if unknown.
std::optional<double> GetParamByName(const WalkParams& params, std::string_view name);

}  // namespace naowalk::walk
