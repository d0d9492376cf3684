// The learning environments: a zero residual is the paper's closed loop bit for bit, a bad
// action changes nothing, and a vector of environments gives the same results on 1 or 3
// threads as the environments one by one.
#include "tools/python/walk_env.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include "tools/loop/closed_loop.h"
#include "tools/loop/noise_file.h"
#include "tools/python/vector_env.h"

namespace naowalk::envs {
namespace {

const std::string kConfigs = std::string(NAOWALK_SOURCE_DIR) + "/configs";

EnvSpec ForwardSpec(Task task, double seconds) {
  EnvSpec spec;
  spec.model = std::make_shared<const sim::RobotModel>(
      sim::LoadRobotModel(std::string(NAOWALK_SOURCE_DIR) + "/models/nao_type0.urdf"));
  spec.scenario = loop::LoadScenario(kConfigs + "/scenarios/forward.yaml");
  spec.params = loop::LoadWalkParams(kConfigs + "/walk_forward.yaml");
  spec.settings.task = task;
  spec.settings.episode_seconds = seconds;
  return spec;
}

TEST(WalkEnv, ZeroResidualIsThePaperClosedLoopBitForBit) {
  const EnvSpec spec = ForwardSpec(Task::kWalkResidual, 2.0);
  WalkEnv env(spec);
  std::vector<float> obs(env.observation_size()), action(env.action_size(), 0.0f);
  env.Reset(7, obs.data());
  StepResult r;
  while (!r.truncated && !r.terminated) r = env.Step(action.data(), obs.data());
  EXPECT_FALSE(r.terminated);
  EXPECT_EQ(env.tick(), 100);

  loop::ClosedLoop closed_loop(spec.model, spec.world);
  loop::PaperWalkController paper(*spec.model, spec.params);
  loop::RunOptions options;
  options.seed = 7;
  options.seconds = 2.0;
  const loop::RunSummary summary =
      closed_loop.Run(loop::ResolveParamsSteps(spec.scenario, spec.params), paper, options);
  EXPECT_EQ(env.world().trajectory_hash(), summary.trajectory_hash);
  EXPECT_DOUBLE_EQ(env.distance_x_m(), summary.distance_x_m);
  EXPECT_GT(env.distance_x_m(), 0.1);
}

TEST(WalkEnv, ZeroStepResidualIsThePaperClosedLoopAndLongerStepsWalkFarther) {
  EnvSpec spec = ForwardSpec(Task::kWalkResidual, 3.0);  // 3 s: the longer steps ramp up first
  spec.settings.residual = Residual::kStep;
  WalkEnv env(spec);
  ASSERT_EQ(env.action_size(), 3);
  EXPECT_EQ(env.action_names()[0], "step_x_m");
  std::vector<float> obs(env.observation_size()), action(3, 0.0f);
  auto walk = [&] {
    env.Reset(7, obs.data());
    StepResult r;
    while (!r.truncated && !r.terminated) r = env.Step(action.data(), obs.data());
    EXPECT_FALSE(r.terminated);
    return env.distance_x_m();
  };
  const double zero = walk();
  loop::ClosedLoop closed_loop(spec.model, spec.world);
  loop::PaperWalkController paper(*spec.model, spec.params);
  loop::RunOptions options;
  options.seed = 7;
  options.seconds = 3.0;
  const loop::RunSummary summary =
      closed_loop.Run(loop::ResolveParamsSteps(spec.scenario, spec.params), paper, options);
  EXPECT_EQ(env.world().trajectory_hash(), summary.trajectory_hash);
  EXPECT_DOUBLE_EQ(zero, summary.distance_x_m);
  action[0] = 1.0f;
  EXPECT_GT(walk(), zero + 0.03);
}

TEST(WalkEnv, StepResidualSettingsAreChecked) {
  EnvSpec spec = ForwardSpec(Task::kWalkResidual, 1.0);
  spec.settings.residual = Residual::kStep;
  spec.settings.residual_joints = {"LHipPitch"};
  EXPECT_THROW(WalkEnv{spec}, std::invalid_argument);
  spec.settings.residual_joints.clear();
  spec.settings.step_scale_theta_rad = 2.0;
  EXPECT_THROW(WalkEnv{spec}, std::invalid_argument);
  EXPECT_EQ(ParseResidual("step+joints"), Residual::kStepAndJoints);
  EXPECT_THROW(ParseResidual("stride"), std::invalid_argument);
}

TEST(WalkEnv, NonFiniteActionIsRejectedAndChangesNothing) {
  WalkEnv env(ForwardSpec(Task::kWalkResidual, 1.0));
  std::vector<float> obs(env.observation_size()), action(env.action_size(), 0.0f);
  env.Reset(1, obs.data());
  env.Step(action.data(), obs.data());
  const uint64_t hash = env.world().trajectory_hash();
  action[3] = std::nanf("");
  EXPECT_THROW(env.CheckAction(action.data()), std::invalid_argument);
  EXPECT_EQ(env.world().trajectory_hash(), hash);
  EXPECT_EQ(env.tick(), 1);
}

TEST(WalkEnv, SameSeedSameEpisodeOtherSeedOtherStart) {
  EnvSpec spec = ForwardSpec(Task::kWalkResidual, 0.5);
  spec.scenario.beam_noise_xy_m = 0.05;
  WalkEnv env(spec);
  std::vector<float> a(env.observation_size()), b(env.observation_size()), c(env.observation_size());
  // A copy: translation() of the temporary GroundTruth would dangle (GCC -Wdangling-pointer).
  auto start = [&]() -> Eigen::Vector3d {
    const sim::GroundTruth truth = env.world().ground_truth();
    return truth.T_WT.translation();
  };
  env.Reset(3, a.data());
  const Eigen::Vector3d start_a = start();
  env.Reset(3, b.data());
  EXPECT_EQ(start(), start_a);
  EXPECT_EQ(a, b);
  env.Reset(4, c.data());
  EXPECT_NE(start(), start_a);
}

// A reset with the seed of the episode just played replays it exactly: the world's sensor
// noise starts over with the seed instead of running on.
TEST(WalkEnv, ResetWithTheSameSeedReplaysAPlayedEpisode) {
  EnvSpec spec = ForwardSpec(Task::kWalkResidual, 1.0);
  loop::ApplyNoise(loop::LoadNoiseConfig(kConfigs + "/noise_ga.yaml"), spec.world, spec.scenario);
  WalkEnv env(spec);
  std::vector<float> obs(env.observation_size()), action(env.action_size(), 0.0f);
  auto play = [&](uint64_t seed) {
    env.Reset(seed, obs.data());
    std::vector<float> trace;
    for (int k = 0; k < 40; ++k) {
      env.Step(action.data(), obs.data());
      trace.insert(trace.end(), obs.begin(), obs.end());
    }
    return std::make_pair(trace, env.world().trajectory_hash());
  };
  const auto first = play(7);
  EXPECT_EQ(play(7), first);
  play(8);
  EXPECT_EQ(play(7), first);
}

TEST(WalkEnv, UnknownTaskNamesTheKnownOnes) {
  try {
    ParseTask("fly");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("walk-residual, push-residual, walk-direct or run, got \"fly\""),
              std::string::npos);
  }
}

std::vector<double> RunVector(int threads) {
  EnvSpec spec = ForwardSpec(Task::kWalkResidual, 0.3);
  spec.scenario.beam_noise_xy_m = 0.02;
  VectorWalkEnv vec(spec, 3, threads);
  const int n = vec.count(), obs_size = vec.env(0).observation_size(), act_size = vec.env(0).action_size();
  std::vector<float> obs(n * obs_size), final_obs(n * obs_size), actions(n * act_size);
  std::vector<double> reward(n), final_return(n), final_distance(n);
  bool terminated[3], truncated[3];
  std::vector<int> final_length(n);
  const BatchOutput out{obs.data(),       reward.data(),       terminated,          truncated,
                        final_obs.data(), final_return.data(), final_length.data(), final_distance.data()};
  vec.Reset(11, obs.data());
  std::vector<double> trace;
  for (int k = 0; k < 40; ++k) {  // 40 steps: two auto-resets of 15-step episodes
    for (int i = 0; i < n * act_size; ++i) actions[i] = static_cast<float>(0.5 * std::sin(0.1 * (k + i)));
    vec.Step(actions.data(), out);
    for (int i = 0; i < n; ++i) trace.push_back(reward[i]);
    for (float o : obs) trace.push_back(o);
  }
  return trace;
}

TEST(VectorWalkEnv, ResultsDoNotDependOnTheThreadCount) {
  const std::vector<double> one = RunVector(1);
  EXPECT_EQ(one, RunVector(2));
  EXPECT_EQ(one, RunVector(3));
}

// push-residual: one push per episode, drawn from the episode seed within the settings; a zero
// residual walks it as the paper's closed loop does with that push in the scenario; a push far
// beyond the table's (20 N s) fells the robot, a null one does not.
TEST(WalkEnv, PushResidualPushesOncePerEpisodeFromTheSeed) {
  EnvSpec spec = ForwardSpec(Task::kPushResidual, 6.0);
  WalkEnv env(spec);
  std::vector<float> obs(env.observation_size()), action(env.action_size(), 0.0f);
  std::vector<double> times;
  for (uint64_t seed : {11u, 12u, 13u, 11u}) {
    env.Reset(seed, obs.data());
    ASSERT_EQ(env.pushes().size(), 1u);
    const loop::Push& p = env.pushes().front();
    EXPECT_GE(p.at_s, spec.settings.push_earliest_s - 1e-9);
    EXPECT_LE(p.at_s, spec.settings.push_latest_s + 1e-9);
    EXPECT_DOUBLE_EQ(p.duration_s, 0.1);
    const double impulse = p.force_n.norm() * p.duration_s;
    EXPECT_GE(impulse, spec.settings.push_min_ns - 1e-9);
    EXPECT_LE(impulse, spec.settings.push_max_ns + 1e-9);
    EXPECT_EQ(p.force_n.z(), 0.0);
    times.push_back(p.at_s);
  }
  EXPECT_EQ(times[0], times[3]);  // the same seed, the same push
  EXPECT_NE(times[0], times[1]);

  // A zero residual is the closed loop with that push.
  env.Reset(12, obs.data());
  loop::Scenario pushed = loop::ResolveParamsSteps(spec.scenario, spec.params);
  pushed.pushes = env.pushes();
  StepResult r;
  while (!r.truncated && !r.terminated) r = env.Step(action.data(), obs.data());
  loop::ClosedLoop closed_loop(spec.model, spec.world);
  loop::PaperWalkController paper(*spec.model, spec.params);
  loop::RunOptions options;
  options.seed = 12;
  options.seconds = 6.0;
  const loop::RunSummary summary = closed_loop.Run(pushed, paper, options);
  EXPECT_EQ(env.world().trajectory_hash(), summary.trajectory_hash);

  for (const double impulse : {0.0, 20.0}) {
    EnvSpec fixed = ForwardSpec(Task::kPushResidual, 6.0);
    fixed.settings.push_min_ns = fixed.settings.push_max_ns = impulse;
    WalkEnv e(fixed);
    e.Reset(5, obs.data());
    StepResult step;
    while (!step.truncated && !step.terminated) step = e.Step(action.data(), obs.data());
    EXPECT_EQ(step.terminated, impulse > 0) << impulse << " N s";
  }
  EnvSpec bad = ForwardSpec(Task::kPushResidual, 6.0);
  bad.settings.push_latest_s = 7.0;  // after the episode
  EXPECT_THROW(WalkEnv{bad}, std::invalid_argument);
}

// The push task's duration is a whole number of ticks, else the episode would give more
// impulse than info()["push"] reports (issue 33, item 2).
TEST(WalkEnv, PushDurationIsAWholeNumberOfTicks) {
  EnvSpec bad = ForwardSpec(Task::kPushResidual, 6.0);
  bad.settings.push_duration_s = 0.03;
  try {
    WalkEnv env(bad);
    FAIL() << "a 0.03 s push was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("push_duration_s: expected a whole number of 0.02 s control ticks"),
              std::string::npos)
        << e.what();
  }
  bad.settings.push_duration_s = 0.04;
  EXPECT_NO_THROW(WalkEnv{bad});
}

// An episode that ends because the world died (QuickStep diverges on this model; the fall
// detector is off, so the dead world does not read as fallen) ended in a fall, as its
// termination says (issue 33, item 5).
TEST(WalkEnv, ADeadWorldIsAFall) {
  EnvSpec spec = ForwardSpec(Task::kWalkResidual, 10.0);
  spec.world.physics.stepper = sim::Stepper::kQuickStep;
  spec.world.fall.min_torso_height_m = 0.0;
  spec.world.fall.min_torso_up_z = -1.0;
  WalkEnv env(spec);
  std::vector<float> obs(env.observation_size()), action(env.action_size(), 0.0f);
  env.Reset(1, obs.data());
  StepResult r;
  while (!r.terminated && !r.truncated) r = env.Step(action.data(), obs.data());
  ASSERT_TRUE(r.status == sim::StepStatus::kNonFinite || r.status == sim::StepStatus::kOdeError)
      << sim::ToString(r.status);
  EXPECT_TRUE(r.terminated);
  EXPECT_FALSE(env.world().fallen());  // what info()["fell"] said before
  EXPECT_TRUE(env.fell());
}

}  // namespace
}  // namespace naowalk::envs
