// The run task (run_task.h): its player and its action path walk the same, its tick allocates
// nothing, its settings are checked by their one table, and a policy that does not fit is refused.
#include "tools/loop/run_task.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "tools/loop/closed_loop.h"
#include "tools/loop/controller_registry.h"
#include "tools/loop/episode.h"
#include "tools/loop/loop_test_util.h"
#include "tools/loop/paper_controller.h"
#include "tools/loop/walk_params_file.h"
#include "walk/leg_kinematics.h"
#include "walk/nao_joints.h"

#include "tools/common/allocation_counter.h"

namespace naowalk::loop {
namespace {

using testing::kConfigs;
using testing::Nao;

// A linear policy: each action component follows the clock's first harmonic (a stepping gait)
// and the pitch rate, so that the run moves and reads the sensors.
std::string LinearRunPolicy(const sim::RobotModel& model) {
  const int n = RunObservationSize(model);
  const int m = static_cast<int>(RunJoints(model).size());
  const int sin_phase = n - 5, cos_phase = n - 4, pitch_rate = 2 * static_cast<int>(model.actuated_joints.size()) + 1;
  std::ostringstream w, zeros, ones, bias;
  for (int i = 0; i < n; ++i) {
    zeros << (i ? ", " : "") << 0;
    ones << (i ? ", " : "") << 1;
  }
  for (int k = 0; k < m; ++k) {
    bias << (k ? ", " : "") << 0.01 * (k % 3);
    for (int i = 0; i < n; ++i) {
      const double v = i == sin_phase ? 0.1 * ((k % 2) ? 1 : -1) : i == cos_phase ? 0.05 : i == pitch_rate ? 0.02 : 0;
      w << ((k || i) ? ", " : "") << v;
    }
  }
  std::ostringstream file;
  file << "format: naowalk-policy-2\ntask: run\ntask_settings: {stride_period_s: 0.3, ramp_s: 0.3}\nnetwork:\n"
       << "  observation_size: " << n << "\n  action_size: " << m << "\n  observation_mean: [" << zeros.str()
       << "]\n  observation_std: [" << ones.str() << "]\n  layers:\n    - {inputs: " << n << ", outputs: " << m
       << ", activation: none, weights: [" << w.str() << "], bias: [" << bias.str() << "]}\n";
  return file.str();
}

Scenario RunScenario(const walk::WalkParams& params) {
  return ResolveParamsSteps(LoadScenario(ScenarioPath(kConfigs, "run")), params);
}

TEST(RunTask, ThePlayerWalksWhatTheActionPathWalks) {
  const walk::WalkParams params = LoadWalkParams(kConfigs + "/walk_forward_ga.yaml");
  const auto policy = std::make_shared<const MlpPolicy>(MlpPolicy::Parse(LinearRunPolicy(*Nao()), "linear.yaml"));
  const std::unique_ptr<Controller> player = MakeController("paper", *Nao(), params, policy);
  RunOptions options;
  options.seed = 7;
  options.seconds = 1.5;
  const RunSummary played = ClosedLoop(Nao(), sim::WorldConfig{}).Run(RunScenario(params), *player, options);

  // The same policy evaluated outside, its action handed in (naowalk.Env's path).
  RunController by_hand(*Nao(), params, RunSettingsOf(*policy));
  WorldBackend world(Nao(), sim::WorldConfig{});
  const Scenario scenario = RunScenario(params);
  Episode episode(world, scenario, by_hand, *Nao());
  EpisodeOptions episode_options;
  episode_options.seconds = 1.5;
  ASSERT_TRUE(episode.Reset(7, episode_options));
  std::vector<float> obs(by_hand.observation_size()), action(by_hand.action_size());
  MlpWorkspace workspace = policy->MakeWorkspace();
  while (!episode.over()) {
    by_hand.WriteObservation(world.sensors(), obs.data());
    policy->Evaluate(obs.data(), action.data(), workspace);
    by_hand.SetAction(action.data());
    episode.Think(episode.Command());
    episode.Act();
  }
  EXPECT_EQ(episode.Summary().trajectory_hash, played.trajectory_hash);
  // The stand pose moved: the policy's gait is not the stand.
  const RunSummary stand =
      ClosedLoop(Nao(), sim::WorldConfig{}).Run(RunScenario(params), *MakeController("stand", *Nao(), params), options);
  EXPECT_NE(stand.trajectory_hash, played.trajectory_hash);
}

TEST(RunTask, ItsTickAllocatesNothing) {
  const walk::WalkParams params = LoadWalkParams(kConfigs + "/walk_forward_ga.yaml");
  const auto policy = std::make_shared<const MlpPolicy>(MlpPolicy::Parse(LinearRunPolicy(*Nao()), "linear.yaml"));
  RunController run(*Nao(), params, RunSettingsOf(*policy), policy);
  sim::SensorReadings sensors;
  sensors.joint_angle_rad.assign(Nao()->actuated_joints.size(), 0.1);
  sensors.joint_rate_radps.assign(Nao()->actuated_joints.size(), 0.0);
  ControllerOutput out;
  out.q_target.assign(Nao()->actuated_joints.size(), 0.0);
  out.joint_velocity_radps.assign(Nao()->actuated_joints.size(), 0.0);
  run.Tick(sensors, StepCommand{}, out);
  g_allocations = 0;
  g_counting = true;
  for (int i = 0; i < 50; ++i) run.Tick(sensors, StepCommand{}, out);
  g_counting = false;
  EXPECT_EQ(g_allocations, 0);
  for (size_t j = 0; j < out.q_target.size(); ++j) EXPECT_TRUE(std::isfinite(out.q_target[j]));
}

TEST(RunTask, TheClockAndRampAreInTheObservation) {
  const walk::WalkParams params = LoadWalkParams(kConfigs + "/walk_forward_ga.yaml");
  RunSettings settings;
  settings.stride_period_s = 0.4;
  settings.ramp_s = 0.2;
  RunController run(*Nao(), params, settings);
  EXPECT_EQ(run.observation_size(), static_cast<int>(RunObservationNames(*Nao()).size()));
  EXPECT_EQ(run.action_size(), 18);  // arms and legs but the hip yaw-pitch
  sim::SensorReadings sensors;
  sensors.joint_angle_rad.assign(Nao()->actuated_joints.size(), 0.0);
  sensors.joint_rate_radps.assign(Nao()->actuated_joints.size(), 0.0);
  ControllerOutput out;
  out.q_target.assign(Nao()->actuated_joints.size(), 0.0);
  std::vector<float> obs(run.observation_size());
  for (int i = 0; i < 5; ++i) run.Tick(sensors, StepCommand{}, out);  // t = 0.1 s: a quarter stride
  run.WriteObservation(sensors, obs.data());
  const int n = run.observation_size();
  EXPECT_NEAR(obs[n - 5], 1.0, 1e-6);   // sin(pi / 2)
  EXPECT_NEAR(obs[n - 4], 0.0, 1e-6);   // cos(pi / 2)
  EXPECT_NEAR(obs[n - 2], -1.0, 1e-6);  // cos(pi)
  EXPECT_NEAR(obs[n - 1], 0.5, 1e-6);   // ramp 0.1 / 0.2
}

TEST(RunTask, SettingsAndPoliciesThatDoNotFitAreRefused) {
  const walk::WalkParams params = LoadWalkParams(kConfigs + "/walk_forward_ga.yaml");
  RunSettings settings;
  settings.stride_period_s = 0.0;
  try {
    RunController run(*Nao(), params, settings);
    FAIL() << "expected a range error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("stride_period_s: expected a number in [0.08, 2] s, got 0"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(SetRunSetting(settings, "stride", 0.3), std::invalid_argument);
  std::string text = LinearRunPolicy(*Nao());
  text.replace(text.find("action_size: 18"), 15, "action_size: 17");
  text.replace(text.find("outputs: 18"), 11, "outputs: 17");
  // 17 rows of weights no longer match: the reader refuses the weights' count first.
  EXPECT_THROW(MlpPolicy::Parse(text, "short.yaml"), sim::ConfigError);
  const auto residual = std::make_shared<const MlpPolicy>(
      MlpPolicy::Load(std::string(NAOWALK_SOURCE_DIR) + "/configs/policies/push_residual.yaml"));
  EXPECT_THROW(RunController(*Nao(), params, RunSettings{}, residual), std::invalid_argument);
  const auto run_policy = std::make_shared<const MlpPolicy>(MlpPolicy::Parse(LinearRunPolicy(*Nao()), "linear.yaml"));
  EXPECT_THROW(MakeController("stand", *Nao(), params, run_policy), std::invalid_argument);
}

TEST(RunTask, TheStepPrimitivePutsTheSolesWhereItSays) {
  const walk::WalkParams params = LoadWalkParams(kConfigs + "/walk_forward_ga.yaml");
  RunSettings settings;
  settings.primitive = 1.0;
  settings.lean_rad = 0.2;
  settings.step_length_m = 0.1;
  settings.lift_m = 0.02;
  settings.stance_height_m = 0.21;
  settings.foot_width_m = 0.01;
  RunController run(*Nao(), params, settings);
  const walk::LegGeometry geometry = LegGeometryOfModel(*Nao(), 0);
  const Eigen::Matrix3d lean = Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  std::vector<double> q = run.InitialPose();
  // t = 0: the left sole starts its stance at the front of the sweep, the right its swing.
  run.StepPrimitive(0.0, q);
  walk::LegAngles left{};
  for (int k = 0; k < 6; ++k)
    left[k] = q[Nao()->FindActuated(walk::kJointNames[walk::FirstLegJoint(walk::Foot::kLeft) + k])];
  const walk::Pose3 sole = walk::LegForwardKinematics(geometry, walk::Foot::kLeft, left);
  const Eigen::Vector3d expected = geometry.HipAnchor(walk::Foot::kLeft) + lean * Eigen::Vector3d(0.05, 0.01, -0.21);
  EXPECT_LT((sole.p - expected).norm(), 0.003);  // the closed form's approximation
  EXPECT_LT((sole.R - lean).norm(), 0.02);       // level on the ground when the torso leans 0.2 rad
  // A quarter stride on, the right sole is at the top of its swing.
  run.StepPrimitive(0.25 * settings.stride_period_s, q);
  walk::LegAngles right{};
  for (int k = 0; k < 6; ++k)
    right[k] = q[Nao()->FindActuated(walk::kJointNames[walk::FirstLegJoint(walk::Foot::kRight) + k])];
  const walk::Pose3 swing = walk::LegForwardKinematics(geometry, walk::Foot::kRight, right);
  const Eigen::Vector3d top = geometry.HipAnchor(walk::Foot::kRight) + lean * Eigen::Vector3d(0.0, -0.01, -0.19);
  EXPECT_LT((swing.p - top).norm(), 0.003);
}

}  // namespace
}  // namespace naowalk::loop
