#include "sim/sensor_model.h"

#include <cmath>
#include <utility>

#include "sim/splitmix64.h"

namespace naowalk::sim {
namespace {

double Quantize(double value, double scale, bool enabled) {
  if (!enabled) return value;
  // SimSpark prints 2 decimals of the value in its own unit (value * scale).
  return std::round(value * scale * 100.0) / 100.0 / scale;
}

}  // namespace

NoiseSource::NoiseSource(uint64_t seed) : state_(SplitMix64(seed) | 1ull) {}

NoiseSource NoiseSource::FromState(uint64_t state) {
  NoiseSource source;
  source.state_ = state;
  return source;
}

double NoiseSource::Normal(double sigma) {
  if (sigma <= 0) return 0.0;
  const double u1 = (static_cast<double>(Next() >> 11) + 1.0) * 0x1.0p-53;
  const double u2 = static_cast<double>(Next() >> 11) * 0x1.0p-53;
  return sigma * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

uint64_t NoiseSource::Next() {
  state_ ^= state_ >> 12;
  state_ ^= state_ << 25;
  state_ ^= state_ >> 27;
  return state_ * 0x2545F4914F6CDD1Dull;
}

SensorModelSettings SensorModelSettingsOf(const WorldConfig& config) {
  SensorModelSettings s;
  s.timing = config.timing;
  s.quantize_like_simspark = config.sensors.quantize_like_simspark;
  s.noise = config.sensors.noise;
  s.step_s = config.physics.step_s;
  s.gravity_mps2 = config.physics.gravity_mps2;
  return s;
}

SensorState InitialSensorState(size_t joint_count, uint64_t noise_seed) {
  SensorState state;
  state.readings.joint_angle_rad.assign(joint_count, 0.0);
  state.readings.joint_rate_radps.assign(joint_count, 0.0);
  state.previous_perceived_angle_rad.assign(joint_count, 0.0);
  state.noise = NoiseSource(noise_seed);
  return state;
}

void Perceive(const SensorModelSettings& settings, const SensedState& sensed, SensorState& state) {
  SensorReadings& r = state.readings;
  const bool q = settings.quantize_like_simspark;
  const SensorNoise& noise = settings.noise;
  const bool simspark = settings.timing == Timing::kSimSpark;
  r.time_s = sensed.time_s;

  // Joints: the perceived angle, and its rate as SimSpark timing or the ideal world gives it.
  for (size_t i = 0; i < r.joint_angle_rad.size(); ++i) {
    const double angle = Quantize(sensed.joint_angle_rad[i] + state.noise.Normal(noise.joint_angle_rad), kRadToDeg, q);
    r.joint_angle_rad[i] = angle;
    if (simspark) {
      r.joint_rate_radps[i] = (angle - state.previous_perceived_angle_rad[i]) / settings.step_s;
      state.previous_perceived_angle_rad[i] = angle;
    } else {
      r.joint_rate_radps[i] =
          Quantize(sensed.joint_rate_radps[i] + state.noise.Normal(noise.joint_rate_radps), kRadToDeg, q);
    }
  }

  // Gyro and accelerometer. SimSpark's accelerometer takes the velocity difference before the
  // physics step, so what it reports after the step is the one taken a cycle earlier.
  const Eigen::Matrix3d& R_WT = sensed.R_WT;
  const Eigen::Vector3d w_T = R_WT.transpose() * sensed.w_WT;
  const Eigen::Vector3d a_W = (sensed.v_WT - state.previous_v_WT) / settings.step_s;
  state.previous_v_WT = sensed.v_WT;
  const Eigen::Vector3d specific_force_T = R_WT.transpose() * (a_W - Eigen::Vector3d(0, 0, settings.gravity_mps2));
  Eigen::Vector3d accel_T = specific_force_T;
  if (simspark) std::swap(accel_T, state.accel_before_step_T);
  for (int k = 0; k < 3; ++k) {
    r.gyro_T[k] = Quantize(w_T[k] + state.noise.Normal(noise.gyro_radps), kRadToDeg, q);
    r.accel_T[k] = Quantize(accel_T[k] + state.noise.Normal(noise.accel_mps2), 1.0, q);
  }

  // Foot force and centre of pressure, as SimSpark's force resistance perceptor: the centre is
  // the contact points' mean weighted by each contact force's magnitude, and a foot whose
  // contacts carry no force (a disabled body) reports its last values.
  std::array<Eigen::Vector3d, 2> force_W{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::array<Eigen::Vector3d, 2> moment{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::array<double, 2> weight{0.0, 0.0};
  std::array<bool, 2> contact{false, false};
  for (const FootContactForce& c : sensed.contacts) {
    force_W[c.foot] += c.f_W;
    const double magnitude = c.f_W.norm();
    moment[c.foot] += magnitude * c.p_W;
    weight[c.foot] += magnitude;
    contact[c.foot] = true;
  }
  for (int side = 0; side < 2; ++side) {
    FootSensor& s = r.feet[side];
    s.in_contact = contact[side];
    if (!sensed.has_foot[side] || !contact[side]) {
      s.force_F.setZero();
      s.force_W.setZero();
      s.cop_F.setZero();
      s.cop_W.setZero();
      continue;
    }
    if (!(weight[side] > 0)) continue;  // contacts without force: keep the last reading
    const Eigen::Matrix3d& R_WF = sensed.R_WF[side];
    const Eigen::Vector3d& p_WF = sensed.p_WF[side];
    const Eigen::Vector3d cop_W = moment[side] / weight[side];
    Eigen::Vector3d f_noisy = force_W[side];
    for (int k = 0; k < 3; ++k) f_noisy[k] += state.noise.Normal(noise.foot_force_n);
    const Eigen::Vector3d f_F = R_WF.transpose() * f_noisy;
    const Eigen::Vector3d c_F = R_WF.transpose() * (cop_W - p_WF);
    // SimSpark's grid lies about the foot body's centre. Every Nao foot has its centre on the
    // grid in x and y, so there the link frame's grid is the same one (as naowalk's golden runs
    // have it); in z (-0.035 m) it is not, so z is put on the grid about the centre.
    for (int k = 0; k < 3; ++k) {
      s.force_F[k] = Quantize(f_F[k], 1.0, q);
      s.cop_F[k] =
          k < 2 ? Quantize(c_F[k], 1.0, q) : Quantize(c_F[k] - sensed.p_FC[side][k], 1.0, q) + sensed.p_FC[side][k];
    }
    s.force_W = f_noisy;
    s.cop_W = cop_W;
  }
}

void PerceiveAfterBeam(const SensorModelSettings& settings, const SensedState& sensed, SensorState& state) {
  state.previous_v_WT.setZero();
  state.accel_before_step_T = Eigen::Vector3d(0, 0, -settings.gravity_mps2);
  Perceive(settings, sensed, state);
  state.readings.time_s = 0.0;
  if (settings.timing == Timing::kSimSpark)  // at rest after the beam
    for (double& rate : state.readings.joint_rate_radps) rate = 0.0;
}

}  // namespace naowalk::sim
