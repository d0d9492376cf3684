#include "walk/engine.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>

// Counts heap allocations so a test can prove the tick path allocation free.
namespace {
long g_allocations = 0;
}  // namespace

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace naowalk::walk {
namespace {

// Feet "side by side" after a stop: same x and yaw to floating-point noise.
constexpr double kSideBySideTolerance = 1e-9;
// A stable loop keeps the estimate within a few cm of the reference (the reference's velocity
// jumps at step boundaries excite it); an unstable one drifts by decimetres.
constexpr double kBoundedLoopErrorM = 0.05;

EngineInput StandingInput(const JointVector& q) {
  EngineInput in;
  in.q_measured = q;
  in.accel_T = Eigen::Vector3d(0.0, 0.0, kGravity);
  for (auto& f : in.feet) {
    f.in_contact = true;
    f.force_z_n = 0.5 * kNaoTotalMassKg * kGravity;
  }
  return in;
}

bool AllFinite(const JointVector& q) {
  for (double v : q) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

bool InTable(WalkPhase from, WalkTrigger trigger, WalkPhase to) {
  for (const WalkTransition& t : WalkTransitionTable()) {
    if (t.from == from && t.trigger == trigger && t.to == to) return true;
  }
  return false;
}

// Ticks with ideal feedback: the measured joints are the previous targets and the IMU reads
// the torso orientation those joints imply with the left sole flat on the ground
// (accelerometer = gravity in T, gyro = finite-difference rate).
struct Loop {
  WalkEngine engine;
  JointVector q;
  Eigen::Matrix3d R_WT_prev = Eigen::Matrix3d::Identity();
  bool first = true;
  explicit Loop(const WalkParams& p) : engine(p, LegGeometry::ForRobotType(p.robot_type)) { q = engine.stand_pose(); }
  EngineOutput Tick(const WalkCommand& cmd) {
    EngineInput in = StandingInput(q);
    in.command = cmd;
    LegAngles ql;
    for (int j = 0; j < 6; ++j) ql[j] = q[FirstLegJoint(Foot::kLeft) + j];
    const Pose3 sole = LegForwardKinematics(LegGeometry::ForRobotType(engine.params().robot_type), Foot::kLeft, ql);
    in.accel_T = sole.R * Eigen::Vector3d(0.0, 0.0, kGravity);
    const Eigen::Matrix3d R_WT = sole.R.transpose();
    if (!first) {
      const Eigen::AngleAxisd aa(Eigen::Matrix3d(R_WT_prev.transpose() * R_WT));
      in.gyro_T = aa.angle() * aa.axis() / kTickS;
    }
    R_WT_prev = R_WT;
    first = false;
    const EngineOutput out = engine.Tick(in);
    q = out.q_target;
    return out;
  }
};

TEST(WalkEngine, StandingInputGivesFiniteIdleTargets) {
  const WalkParams p;
  WalkEngine engine(p, LegGeometry::ForRobotType(0));
  EngineOutput out;
  for (int k = 0; k < 50; ++k) out = engine.Tick(StandingInput(engine.stand_pose()));
  EXPECT_EQ(out.phase, WalkPhase::kIdle);
  EXPECT_FALSE(out.fault);
  EXPECT_FALSE(out.ik_clamped);
  EXPECT_TRUE(AllFinite(out.q_target));
  // Bent knees at the walking height, arms hanging.
  EXPECT_GT(out.q_target[Index(Joint::kLKneePitch)], 0.3);
  EXPECT_NEAR(out.q_target[Index(Joint::kLShoulderPitch)], M_PI / 2, 1e-12);
  EXPECT_NEAR(out.left_foot_W.y_m, 0.5 * p.foot_separation_m, 1e-12);
}

TEST(WalkEngine, NanInputFaultsAndHoldsFiniteTargets) {
  WalkEngine engine(WalkParams{}, LegGeometry::ForRobotType(0));
  const EngineOutput good = engine.Tick(StandingInput(engine.stand_pose()));
  EngineInput bad = StandingInput(engine.stand_pose());
  bad.gyro_T.x() = std::numeric_limits<double>::quiet_NaN();
  const EngineOutput out = engine.Tick(bad);
  EXPECT_TRUE(out.fault);
  EXPECT_TRUE(AllFinite(out.q_target));
  EXPECT_EQ(out.q_target, good.q_target);
  EngineInput invalid = StandingInput(engine.stand_pose());
  invalid.sensors_valid = false;
  EXPECT_TRUE(engine.Tick(invalid).fault);
  EngineInput inf_joint = StandingInput(engine.stand_pose());
  inf_joint.q_measured[3] = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(engine.Tick(inf_joint).fault);
  EXPECT_FALSE(engine.Tick(StandingInput(engine.stand_pose())).fault);
}

TEST(WalkEngine, RejectsBadParams) {
  WalkParams p;
  p.t_ss_s = 0.02;
  try {
    WalkEngine engine(p, LegGeometry::ForRobotType(0));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "walk params: t_ss_s: expected a number in [0.04, 1] s, got 0.02");
  }
  EXPECT_THROW(WalkEngine(WalkParams{}, LegGeometry::ForRobotType(2)), std::invalid_argument);
}

void WalkThenStop(const WalkParams& p, const WalkCommand& cmd, double walk_s, EngineOutput* walked,
                  EngineOutput* stopped) {
  Loop loop(p);
  WalkPhase prev = WalkPhase::kIdle;
  int prev_steps = 0;
  const int walk_ticks = static_cast<int>(walk_s / kTickS);
  for (int k = 0; k < walk_ticks + 400; ++k) {
    WalkCommand c = cmd;
    if (k >= walk_ticks) c.walk = false;
    const EngineOutput out = loop.Tick(c);
    ASSERT_TRUE(AllFinite(out.q_target)) << k;
    ASSERT_FALSE(out.fault) << k;
    ASSERT_TRUE(out.pelvis_ref_W.allFinite() && out.pelvis_est_W.allFinite());
    if (out.phase != prev || out.step_count != prev_steps) {
      // Every phase change, and every new step, is a row of the transition table.
      bool ok = false;
      for (const WalkTransition& t : WalkTransitionTable()) {
        ok = ok || (t.from == prev && t.to == out.phase);
      }
      EXPECT_TRUE(ok) << ToString(prev) << " -> " << ToString(out.phase);
    }
    prev = out.phase;
    prev_steps = out.step_count;
    if (k == walk_ticks - 1) *walked = out;
    *stopped = out;
  }
}

TEST(WalkEngine, WalksForwardThenStopsWithFeetSideBySide) {
  const WalkParams p;
  WalkCommand cmd;
  cmd.walk = true;
  cmd.step_x_m = 0.04;
  EngineOutput walked, stopped;
  WalkThenStop(p, cmd, 5.0, &walked, &stopped);
  EXPECT_GT(walked.step_count, 15);
  EXPECT_GT(walked.left_foot_W.x_m, 0.4);
  EXPECT_GT(walked.right_foot_W.x_m, 0.4);
  EXPECT_GT(walked.pelvis_ref_W.x(), 0.4);
  EXPECT_EQ(stopped.phase, WalkPhase::kIdle);
  EXPECT_NEAR(stopped.left_foot_W.x_m, stopped.right_foot_W.x_m, kSideBySideTolerance);
  EXPECT_NEAR(stopped.left_foot_W.yaw_rad, stopped.right_foot_W.yaw_rad, kSideBySideTolerance);
  EXPECT_NEAR(stopped.left_foot_W.y_m - stopped.right_foot_W.y_m, p.foot_separation_m, kSideBySideTolerance);
  // The COM reference ends centred between the feet.
  EXPECT_NEAR(stopped.pelvis_ref_W.y(), 0.5 * (stopped.left_foot_W.y_m + stopped.right_foot_W.y_m), 0.01);
  std::printf("5 s forward: %d steps, feet at x = %.3f / %.3f m\n", walked.step_count, walked.left_foot_W.x_m,
              walked.right_foot_W.x_m);
}

TEST(WalkEngine, DoubleSupportWalkAndTurn) {
  WalkParams p;
  p.t_ds_s = 0.06;
  WalkCommand cmd;
  cmd.walk = true;
  cmd.step_x_m = 0.03;
  cmd.step_y_m = -0.01;
  cmd.step_theta_rad = -0.1;
  EngineOutput walked, stopped;
  WalkThenStop(p, cmd, 4.0, &walked, &stopped);
  EXPECT_LT(walked.left_foot_W.yaw_rad, -0.5);  // turned right (clockwise)
  EXPECT_LT(walked.pelvis_ref_W.y(), -0.05);    // drifted right
  EXPECT_EQ(stopped.phase, WalkPhase::kIdle);
  EXPECT_NEAR(stopped.left_foot_W.yaw_rad, stopped.right_foot_W.yaw_rad, kSideBySideTolerance);
}

TEST(WalkEngine, TickIsAllocationFreeAndIkStaysInRange) {
  Loop loop{WalkParams{}};
  WalkCommand cmd{true, 0.05, 0.01, 0.1};
  int clamped = 0;
  const long before = g_allocations;
  for (int k = 0; k < 500; ++k) {
    if (k > 400) cmd.walk = false;
    clamped += loop.Tick(cmd).ik_clamped;
  }
  EXPECT_EQ(g_allocations - before, 0);
  EXPECT_EQ(clamped, 0);
}

TEST(WalkEngine, ClosedLoopStaysOnReferenceForEveryFeedbackGain) {
  // With ideal feedback the estimate must stay near the reference whatever share of the LQG
  // correction is applied (a diverging loop would drift by decimetres and clamp the IK).
  // The harness IMU takes the left sole as flat and fixed, which is only exact without turning,
  // so the full gain is checked on a straight walk and the partial gains on an omni walk.
  struct Case {
    double gain;
    WalkCommand cmd;
  };
  for (const Case& c :
       {Case{0.0, {true, 0.06, 0.02, -0.1}}, Case{0.5, {true, 0.06, 0.02, -0.1}}, Case{1.0, {true, 0.05, 0.0, 0.0}}}) {
    const double gain = c.gain;
    WalkParams p;
    p.feedback_gain = gain;
    Loop loop{p};
    double max_err = 0.0;
    int clamped = 0;
    for (int k = 0; k < 600; ++k) {
      WalkCommand cmd = c.cmd;
      cmd.walk = k < 450;
      const EngineOutput out = loop.Tick(cmd);
      max_err = std::max(max_err, (out.pelvis_est_W - out.pelvis_ref_W).head<2>().norm());
      clamped += out.ik_clamped;
    }
    std::printf("feedback_gain %.1f: max |estimate - reference| %.4f m\n", gain, max_err);
    EXPECT_LT(max_err, kBoundedLoopErrorM) << gain;
    EXPECT_EQ(clamped, 0) << gain;
  }
}

TEST(WalkEngine, DeterministicBitIdentical) {
  Loop a{WalkParams{}};
  Loop b{WalkParams{}};
  WalkCommand cmd;
  cmd.walk = true;
  cmd.step_x_m = 0.05;
  cmd.step_theta_rad = 0.1;
  for (int k = 0; k < 300; ++k) {
    const EngineOutput oa = a.Tick(cmd);
    const EngineOutput ob = b.Tick(cmd);
    ASSERT_EQ(std::memcmp(oa.q_target.data(), ob.q_target.data(), sizeof(JointVector)), 0) << k;
    ASSERT_EQ(std::memcmp(oa.pelvis_est_W.data(), ob.pelvis_est_W.data(), 3 * sizeof(double)), 0);
    ASSERT_EQ(oa.phase, ob.phase);
  }
}

// The robot slips left at a constant 0.05 rad/s on top of the turn its feet are planned to make;
// the gyro measures both. Without the heading hold the planned feet never turn and the slip
// adds up; with it the steps turn right and the torso's real yaw stays near zero.
TEST(WalkEngine, HeadingHoldTurnsBackAMeasuredYawDrift) {
  const double drift_radps = 0.05, walk_s = 4.0;
  double planned_yaw[2], real_yaw[2];
  for (int hold = 0; hold < 2; ++hold) {
    WalkParams p;
    p.heading_gain = hold ? 0.3 : 0.0;
    WalkEngine engine(p, LegGeometry::ForRobotType(0));
    EngineOutput out;
    JointVector q = engine.stand_pose();
    double yaw_planned = 0.0, gyro_yaw_radps = drift_radps, t = 0.0;
    for (int k = 0; k * kTickS < walk_s; ++k) {
      EngineInput in = StandingInput(q);
      in.command = WalkCommand{true, 0.04, 0.0, 0.0};
      in.gyro_T.z() = gyro_yaw_radps;
      out = engine.Tick(in);
      q = out.q_target;
      t += kTickS;
      // What the gyro reads next: the turn the planned feet made plus the slip.
      const double previous = yaw_planned;
      yaw_planned = 0.5 * (out.left_foot_W.yaw_rad + out.right_foot_W.yaw_rad);
      gyro_yaw_radps = (yaw_planned - previous) / kTickS + drift_radps;
    }
    EXPECT_GT(out.step_count, 8);
    planned_yaw[hold] = yaw_planned;
    real_yaw[hold] = yaw_planned + drift_radps * t;
  }
  EXPECT_NEAR(planned_yaw[0], 0.0, 1e-12);
  EXPECT_NEAR(real_yaw[0], drift_radps * walk_s, 0.03);
  EXPECT_LT(planned_yaw[1], -0.5 * drift_radps * walk_s);
  EXPECT_LT(std::abs(real_yaw[1]), 0.3 * drift_radps * walk_s);
}

TEST(WalkEngine, ToStringNamesPhases) {
  EXPECT_STREQ(ToString(WalkPhase::kIdle), "Idle");
  EXPECT_STREQ(ToString(WalkPhase::kDoubleSupport), "DoubleSupport");
  EXPECT_TRUE(InTable(WalkPhase::kIdle, WalkTrigger::kWalkCommand, WalkPhase::kInitialize));
}

}  // namespace
}  // namespace naowalk::walk
