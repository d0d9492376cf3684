// The sensor model without a simulator: SimSpark's rounding, the joint rate from the last two
// perceived angles, the accelerometer one cycle stale, foot force and centre of pressure from
// contact forces, and seeded noise.
#include "sim/sensor_model.h"

#include <gtest/gtest.h>

#include <cmath>

namespace naowalk::sim {
namespace {

constexpr size_t kJoints = 3;
constexpr double kStep = 0.02;
constexpr double kDeg = M_PI / 180.0;
// SimSpark prints two decimals: a rounded value is within half a hundredth of its unit.
constexpr double kHalfHundredthDeg = 0.005 * kDeg;
constexpr double kRoundingSlack = 1e-12;  // the conversion back from degrees

SensorModelSettings Settings(Timing timing = Timing::kSimSpark, bool quantize = true) {
  SensorModelSettings s;
  s.timing = timing;
  s.quantize_like_simspark = quantize;
  s.step_s = kStep;
  s.gravity_mps2 = -9.81;
  return s;
}

SensedState AtRest() {
  SensedState sensed;
  sensed.joint_angle_rad.assign(kJoints, 0.0);
  sensed.joint_rate_radps.assign(kJoints, 0.0);
  sensed.has_foot = {true, true};
  return sensed;
}

TEST(SensorModelTest, AnglesAreRoundedToSimSparksHundredthOfADegree) {
  SensorState state = InitialSensorState(kJoints, 1);
  SensedState sensed = AtRest();
  sensed.joint_angle_rad = {0.123456789, -1.0, 2.5e-5};
  Perceive(Settings(), sensed, state);
  for (size_t i = 0; i < kJoints; ++i) {
    const double reading = state.readings.joint_angle_rad[i];
    EXPECT_LE(std::abs(reading - sensed.joint_angle_rad[i]), kHalfHundredthDeg + kRoundingSlack) << i;
    const double hundredths = reading / kDeg * 100.0;
    EXPECT_NEAR(hundredths, std::round(hundredths), 1e-6) << i;
  }
  EXPECT_EQ(state.readings.joint_angle_rad[2], 0.0);  // 0.0014 deg rounds to 0

  SensorState raw = InitialSensorState(kJoints, 1);
  Perceive(Settings(Timing::kSimSpark, false), sensed, raw);
  EXPECT_EQ(raw.readings.joint_angle_rad, sensed.joint_angle_rad);
}

TEST(SensorModelTest, SimSparkRateIsTheChangeOfTheLastTwoPerceivedAngles) {
  SensorState state = InitialSensorState(kJoints, 1);
  SensedState sensed = AtRest();
  sensed.joint_angle_rad = {0.1, 0.2, 0.3};
  sensed.joint_rate_radps = {50.0, 50.0, 50.0};  // the true rate: never reported in SimSpark timing
  PerceiveAfterBeam(Settings(), sensed, state);
  EXPECT_EQ(state.readings.time_s, 0.0);
  EXPECT_EQ(state.readings.joint_rate_radps, std::vector<double>(kJoints, 0.0));  // at rest after a beam
  const std::vector<double> first = state.readings.joint_angle_rad;

  sensed.time_s = kStep;
  sensed.joint_angle_rad = {0.11, 0.19, 0.3004};
  Perceive(Settings(), sensed, state);
  for (size_t i = 0; i < kJoints; ++i)
    EXPECT_EQ(state.readings.joint_rate_radps[i], (state.readings.joint_angle_rad[i] - first[i]) / kStep) << i;
  EXPECT_EQ(state.previous_perceived_angle_rad, state.readings.joint_angle_rad);
  EXPECT_EQ(state.readings.time_s, kStep);

  // The ideal timing reports the true rate instead.
  SensorState ideal = InitialSensorState(kJoints, 1);
  Perceive(Settings(Timing::kIdeal, false), sensed, ideal);
  EXPECT_EQ(ideal.readings.joint_rate_radps, sensed.joint_rate_radps);
}

TEST(SensorModelTest, SimSparkAccelerometerIsOneCycleStale) {
  // Constant acceleration a from rest: the ideal accelerometer reads a - g from the first step,
  // SimSpark's the reading of the step before (+g up after the beam).
  const Eigen::Vector3d a_W(1.0, -2.0, 0.5), g_W(0, 0, -9.81);
  SensorState simspark = InitialSensorState(kJoints, 1), ideal = InitialSensorState(kJoints, 1);
  SensedState sensed = AtRest();
  sensed.R_WT = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  PerceiveAfterBeam(Settings(Timing::kSimSpark, false), sensed, simspark);
  PerceiveAfterBeam(Settings(Timing::kIdeal, false), sensed, ideal);
  const Eigen::Vector3d up_T = sensed.R_WT.transpose() * -g_W;
  EXPECT_TRUE(simspark.readings.accel_T.isApprox(up_T, 1e-12));
  Eigen::Vector3d previous_ideal = ideal.readings.accel_T;
  for (int k = 1; k <= 4; ++k) {
    sensed.v_WT = a_W * (k * kStep);
    Perceive(Settings(Timing::kSimSpark, false), sensed, simspark);
    Perceive(Settings(Timing::kIdeal, false), sensed, ideal);
    EXPECT_TRUE(ideal.readings.accel_T.isApprox(sensed.R_WT.transpose() * (a_W - g_W), 1e-9)) << k;
    EXPECT_EQ(simspark.readings.accel_T, previous_ideal) << k;
    previous_ideal = ideal.readings.accel_T;
  }
}

TEST(SensorModelTest, FootForceAndCentreOfPressureFromContactForces) {
  SensorState state = InitialSensorState(kJoints, 1);
  SensedState sensed = AtRest();
  sensed.R_WF[0] = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  sensed.p_WF[0] = Eigen::Vector3d(1.0, 2.0, 0.05);
  // Two contacts of the left foot: 10 N and 30 N (with a 40 N sideways part on the second).
  sensed.contacts = {{0, Eigen::Vector3d(1.1, 2.0, 0.0), Eigen::Vector3d(0, 0, 10)},
                     {0, Eigen::Vector3d(1.0, 2.1, 0.0), Eigen::Vector3d(40, 0, 30)}};
  Perceive(Settings(Timing::kSimSpark, false), sensed, state);
  const FootSensor& left = state.readings.feet[0];
  EXPECT_TRUE(left.in_contact);
  EXPECT_TRUE(left.force_W.isApprox(Eigen::Vector3d(40, 0, 40), 1e-12));
  // Weighted by each force's magnitude: 10 N and 50 N.
  const Eigen::Vector3d cop_W = (10.0 * Eigen::Vector3d(1.1, 2.0, 0.0) + 50.0 * Eigen::Vector3d(1.0, 2.1, 0.0)) / 60.0;
  EXPECT_TRUE(left.cop_W.isApprox(cop_W, 1e-12));
  // Foot frame: the foot is turned 90 deg left, so world +x is foot -y.
  EXPECT_TRUE(left.force_F.isApprox(Eigen::Vector3d(0, -40, 40), 1e-12));
  EXPECT_TRUE(left.cop_F.isApprox(sensed.R_WF[0].transpose() * (cop_W - sensed.p_WF[0]), 1e-12));
  const FootSensor& right = state.readings.feet[1];
  EXPECT_FALSE(right.in_contact);
  EXPECT_EQ(right.force_W, Eigen::Vector3d::Zero());

  // Contacts that carry no force (a disabled body) keep the last reading; no contact clears it.
  const FootSensor before = left;
  for (auto& c : sensed.contacts) c.f_W.setZero();
  Perceive(Settings(Timing::kSimSpark, false), sensed, state);
  EXPECT_TRUE(state.readings.feet[0].in_contact);
  EXPECT_EQ(state.readings.feet[0].force_W, before.force_W);
  EXPECT_EQ(state.readings.feet[0].cop_F, before.cop_F);
  sensed.contacts.clear();
  Perceive(Settings(Timing::kSimSpark, false), sensed, state);
  EXPECT_FALSE(state.readings.feet[0].in_contact);
  EXPECT_EQ(state.readings.feet[0].cop_W, Eigen::Vector3d::Zero());

  // Rounded like SimSpark: newtons and metres to two decimals.
  sensed.contacts = {{0, Eigen::Vector3d(1.0123, 2.0456, 0.0), Eigen::Vector3d(0.1234, 0, 12.3456)}};
  Perceive(Settings(), sensed, state);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(state.readings.feet[0].force_F[k] * 100, std::round(state.readings.feet[0].force_F[k] * 100), 1e-9);
    EXPECT_NEAR(state.readings.feet[0].cop_F[k] * 100, std::round(state.readings.feet[0].cop_F[k] * 100), 1e-9);
  }
}

SensorModelSettings Noisy() {
  SensorModelSettings s = Settings(Timing::kIdeal, false);
  s.noise = {0.01, 0.02, 0.03, 0.04, 0.5};
  return s;
}

std::vector<double> Flatten(const SensorReadings& r) {
  std::vector<double> v = r.joint_angle_rad;
  v.insert(v.end(), r.joint_rate_radps.begin(), r.joint_rate_radps.end());
  for (int k = 0; k < 3; ++k) v.insert(v.end(), {r.gyro_T[k], r.accel_T[k], r.feet[0].force_W[k]});
  return v;
}

TEST(SensorModelTest, NoiseIsDeterminedByTheSeedAndTheSavedState) {
  SensedState sensed = AtRest();
  sensed.contacts = {{0, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 20)}};
  SensorState a = InitialSensorState(kJoints, 7), b = InitialSensorState(kJoints, 7),
              c = InitialSensorState(kJoints, 8);
  for (int k = 0; k < 10; ++k) {
    Perceive(Noisy(), sensed, a);
    Perceive(Noisy(), sensed, b);
    Perceive(Noisy(), sensed, c);
    EXPECT_EQ(Flatten(a.readings), Flatten(b.readings)) << k;
    EXPECT_NE(Flatten(a.readings), Flatten(c.readings)) << k;
  }
  // A copied state (as World::SaveState keeps it) continues the same stream.
  SensorState saved = a;
  saved.noise = NoiseSource::FromState(a.noise.state());
  Perceive(Noisy(), sensed, a);
  Perceive(Noisy(), sensed, saved);
  EXPECT_EQ(Flatten(a.readings), Flatten(saved.readings));

  // Zero sigma draws nothing: a noiseless perception leaves the stream where it was.
  SensorState quiet = InitialSensorState(kJoints, 7);
  const uint64_t before = quiet.noise.state();
  Perceive(Settings(), sensed, quiet);
  EXPECT_EQ(quiet.noise.state(), before);
}

TEST(SensorModelTest, NoiseHasTheConfiguredSpread) {
  NoiseSource noise(3);
  constexpr int kDraws = 200000;
  constexpr double kSigma = 0.5;
  constexpr double kTolerance = 0.01;  // about 4 standard errors of the mean and of sigma
  double sum = 0, sum_sq = 0;
  for (int k = 0; k < kDraws; ++k) {
    const double x = noise.Normal(kSigma);
    sum += x;
    sum_sq += x * x;
  }
  const double mean = sum / kDraws;
  EXPECT_NEAR(mean, 0.0, kTolerance);
  EXPECT_NEAR(std::sqrt(sum_sq / kDraws - mean * mean), kSigma, kTolerance);
}

}  // namespace
}  // namespace naowalk::sim
