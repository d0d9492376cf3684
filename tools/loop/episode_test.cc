// The one episode over its backends, the servo stage and the controller registry.
#include "tools/loop/episode.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "sim/splitmix64.h"
#include "tools/loop/closed_loop.h"
#include "tools/loop/controller_registry.h"
#include "tools/loop/paper_controller.h"

#include "tools/loop/loop_test_util.h"

namespace naowalk::loop {
namespace {

using testing::kConfigs;
using testing::Nao;

Scenario Forward(const walk::WalkParams& params) {
  return ResolveParamsSteps(LoadScenario(ScenarioPath(kConfigs, "forward")), params);
}

TEST(Episode, TickedByHandItWalksWhatTheClosedLoopWalks) {
  const walk::WalkParams params = LoadWalkParams(kConfigs + "/walk_forward_ga.yaml");
  const Scenario scenario = Forward(params);
  PaperWalkController controller(*Nao(), params);
  RunOptions options;
  options.seed = 5;
  options.seconds = 2.0;
  const RunSummary closed = ClosedLoop(Nao(), sim::WorldConfig{}).Run(scenario, controller, options);

  WorldBackend world(Nao(), sim::WorldConfig{});
  Episode episode(world, scenario, controller, *Nao());
  EpisodeOptions episode_options;
  episode_options.seconds = 2.0;
  ASSERT_TRUE(episode.Reset(5, episode_options));
  int ticks = 0;
  while (!episode.over()) {
    episode.Think(episode.Command());
    episode.Act();
    ++ticks;
  }
  EXPECT_EQ(ticks, 100);
  const RunSummary by_hand = episode.Summary();
  EXPECT_EQ(by_hand.trajectory_hash, closed.trajectory_hash);
  EXPECT_EQ(by_hand.distance_x_m, closed.distance_x_m);
  EXPECT_EQ(by_hand.body_forward_m, closed.body_forward_m);
  EXPECT_GT(closed.distance_x_m, 0.5);
}

TEST(Episode, RefusesAScenarioWithUnresolvedParamsSteps) {
  const walk::WalkParams params = LoadWalkParams(kConfigs + "/walk_forward.yaml");
  const Scenario unresolved = LoadScenario(ScenarioPath(kConfigs, "forward"));
  ASSERT_TRUE(unresolved.HasParamsSteps());
  PaperWalkController controller(*Nao(), params);
  WorldBackend world(Nao(), sim::WorldConfig{});
  EXPECT_THROW(Episode(world, unresolved, controller, *Nao()), std::invalid_argument);
}

// A push's impulse measured from the whole robot's momentum: in a world without gravity, drag
// or ground contact (the feet start 0.5 mm up and the push lifts the robot), the only external
// force is the push, so M (v_COM after - v_COM before) = force * duration, exactly as reported.
// The joints' forces are internal and leave the momentum alone.
TEST(Episode, APushGivesTheImpulseOfForceTimesDuration) {
  sim::WorldConfig config;
  config.physics.gravity_mps2 = 0.0;
  config.physics.linear_drag = config.physics.angular_drag = 0.0;
  config.physics.auto_disable = false;
  const walk::WalkParams params = LoadWalkParams(kConfigs + "/walk_forward.yaml");
  const std::unique_ptr<Controller> stand = MakeController("stand", *Nao(), params);
  double mass_kg = 0.0;
  for (const sim::LinkSpec& link : Nao()->links) mass_kg += link.mass_kg;
  for (const double duration_s : {0.02, 0.04, 0.1, 0.3}) {
    Scenario scenario = Forward(params);
    const Eigen::Vector3d force_n(1.5, -0.5, 12.0);
    scenario.pushes = {Push{0.2, force_n, duration_s}};
    WorldBackend world(Nao(), config);
    Episode episode(world, scenario, *stand, *Nao());
    std::vector<Eigen::Vector3d> p_WCom;
    EpisodeOptions options;
    options.seconds = 0.7;
    options.on_tick = [&](const TickView& v) { p_WCom.push_back(v.truth.p_WCom); };
    episode.Run(3, options);
    ASSERT_EQ(p_WCom.size(), 35u);
    // COM velocities from whole ticks before the push (t = 0.1 s) and after it (the last).
    const Eigen::Vector3d v_before = (p_WCom[5] - p_WCom[4]) / kControlPeriodS;
    const Eigen::Vector3d v_after = (p_WCom[34] - p_WCom[33]) / kControlPeriodS;
    const Eigen::Vector3d impulse_ns = mass_kg * (v_after - v_before);
    // ODE keeps the momentum to rounding; a tick more or less would be off by force * 0.02.
    constexpr double kImpulseToleranceNs = 1e-6;
    EXPECT_NEAR((impulse_ns - force_n * duration_s).norm(), 0.0, kImpulseToleranceNs)
        << "duration " << duration_s << " s: measured " << impulse_ns.transpose() << " N s";
  }
}

// A push of a duration that is no whole number of ticks would get the force on every tick that
// starts inside it (0.03 s: two ticks, 4/3 of force * duration): refused, naming the key.
TEST(Episode, RefusesAPushOfNoWholeNumberOfTicks) {
  const walk::WalkParams params = LoadWalkParams(kConfigs + "/walk_forward.yaml");
  const std::unique_ptr<Controller> stand = MakeController("stand", *Nao(), params);
  Scenario scenario = Forward(params);
  scenario.pushes = {Push{1.0, Eigen::Vector3d(10, 0, 0), 0.03}};
  WorldBackend world(Nao(), sim::WorldConfig{});
  try {
    Episode episode(world, scenario, *stand, *Nao());
    FAIL() << "a 0.03 s push was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pushes[0].duration_s: expected a whole number of 0.02 s control ticks"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("got 0.03"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(IsWholeTicks(0.1));
  EXPECT_TRUE(IsWholeTicks(0.02 * 7));
  EXPECT_FALSE(IsWholeTicks(0.01));
  EXPECT_FALSE(IsWholeTicks(0.0));
  EXPECT_FALSE(IsWholeTicks(std::nan("")));
}

// The one uniform draw of the seeded streams (the beam noise here, the push task's pushes): the
// top 53 bits of SplitMix64's next value, scaled exactly into [0, 1).
TEST(SplitMix64, TheUniformDrawIsTheTop53BitsOfTheNextValue) {
  uint64_t state = 0;
  EXPECT_EQ(sim::UniformFromSplitMix64(state), static_cast<double>(0xe220a8397b1dcdafull >> 11) * 0x1.0p-53);
  uint64_t a = 7, b = 7;
  for (int k = 0; k < 1000; ++k) {
    const double u = sim::UniformFromSplitMix64(a);
    EXPECT_EQ(u, static_cast<double>(sim::NextSplitMix64(b) >> 11) * 0x1.0p-53);
    EXPECT_TRUE(u >= 0.0 && u < 1.0) << u;
  }
}

// A robot that stands still, perceives nothing new and fails on its fourth step: the episode
// ends there and scores the three steps it had.
class FailingBackend : public Backend {
 public:
  explicit FailingBackend(size_t joints) { sensors_.joint_angle_rad.assign(joints, 0.0); }
  bool Start(uint64_t, const sim::BeamPose&, ServoStage&) override { return true; }
  const sim::SensorReadings& sensors() const override { return sensors_; }
  void Send(const ControllerOutput&, const std::vector<double>& velocity) override { last_velocity_ = velocity; }
  void Push(const Eigen::Vector3d&) override {}
  std::string name() const override { return "a failing backend"; }
  sim::StepStatus Step() override {
    ++steps_;
    sensors_.time_s = 0.02 * steps_;
    truth_.T_WT.translation().x() = 0.01 * steps_;
    return sim::StepStatus::kOk;
  }
  const sim::GroundTruth& truth() const override { return truth_; }
  double heading_rad() const override { return 0.0; }
  bool fallen() const override { return false; }
  double time_s() const override { return sensors_.time_s; }
  uint64_t trajectory_hash() const override { return 42; }
  bool failed() const override { return steps_ >= 4; }
  std::vector<double> last_velocity_;

 private:
  sim::SensorReadings sensors_;
  sim::GroundTruth truth_;
  int steps_ = 0;
};

TEST(Episode, EndsWithoutTheTickOfAFailedBackend) {
  const walk::WalkParams params = LoadWalkParams(kConfigs + "/walk_forward.yaml");
  const Scenario scenario = Forward(params);
  const std::unique_ptr<Controller> stand = MakeController("stand", *Nao(), params);
  FailingBackend backend(Nao()->actuated_joints.size());
  Episode episode(backend, scenario, *stand, *Nao());
  const RunSummary s = episode.Run(0, EpisodeOptions{});
  EXPECT_DOUBLE_EQ(s.sim_time_s, 0.06);
  EXPECT_DOUBLE_EQ(s.distance_x_m, 0.03);
  EXPECT_EQ(s.trajectory_hash, 42u);
  EXPECT_FALSE(s.fell);
}

// A controller that sends its own velocities, some beyond the joints' limits or not finite.
class VelocityController : public Controller {
 public:
  explicit VelocityController(size_t joints) : joints_(joints) {}
  std::vector<double> InitialPose() const override { return std::vector<double>(joints_, 0.0); }
  void Reset() override {}
  void Tick(const sim::SensorReadings&, const StepCommand&, ControllerOutput& out) override {
    for (size_t i = 0; i < joints_; ++i) out.joint_velocity_radps[i] = i == 0 ? 100.0 : i == 1 ? NAN : 0.5;
    out.sends_velocities = true;
  }

 private:
  size_t joints_;
};

TEST(ServoStage, PassesAControllersOwnVelocitiesThroughWithinTheLimits) {
  const size_t n = Nao()->actuated_joints.size();
  VelocityController controller(n);
  const walk::WalkParams params = LoadWalkParams(kConfigs + "/walk_forward.yaml");
  const Scenario scenario = Forward(params);
  FailingBackend backend(n);
  Episode episode(backend, scenario, controller, *Nao());
  ASSERT_TRUE(episode.Reset(0, EpisodeOptions{}));
  episode.Tick();
  const double limit = Nao()->joints[Nao()->actuated_joints[0]].velocity_limit_radps;
  ASSERT_EQ(backend.last_velocity_.size(), n);
  EXPECT_EQ(backend.last_velocity_[0], limit);
  EXPECT_EQ(backend.last_velocity_[1], 0.0);
  EXPECT_EQ(backend.last_velocity_[2], 0.5);
}

TEST(ServoStage, TurnsTargetsIntoTheVelocitiesOfItsGain) {
  ServoStage servo(*Nao(), ServoSettings{10.0, false});
  const size_t n = Nao()->actuated_joints.size();
  ControllerOutput out;
  out.q_target.assign(n, 0.01);
  std::vector<double> velocity;
  servo.Compute(std::vector<double>(n, 0.0), out, velocity);
  for (double v : velocity) EXPECT_DOUBLE_EQ(v, 0.1);
}

TEST(ControllerRegistry, NamesItsControllersAndRefusesOthersByName) {
  const std::vector<std::string> names = ControllerNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "paper"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "stand"), names.end());
  const walk::WalkParams params;
  try {
    MakeController("moonwalk", *Nao(), params);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("controller: expected one of ", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("paper"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("got \"moonwalk\""), std::string::npos);
  }
  RegisterController("still", [](const sim::RobotModel& model, const walk::WalkParams& p) {
    return MakeController("stand", model, p);
  });
  EXPECT_NE(MakeController("still", *Nao(), params), nullptr);
}

TEST(ControllerRegistry, TheStandControllerHoldsThePaperEnginesStandPose) {
  const walk::WalkParams params = LoadWalkParams(kConfigs + "/walk_forward.yaml");
  const std::unique_ptr<Controller> stand = MakeController("stand", *Nao(), params);
  EXPECT_EQ(stand->InitialPose(), PaperWalkController(*Nao(), params).InitialPose());
  RunOptions options;
  options.seconds = 3.0;
  const RunSummary s = ClosedLoop(Nao(), sim::WorldConfig{}).Run(Forward(params), *stand, options);
  EXPECT_FALSE(s.fell);
  EXPECT_LT(std::abs(s.distance_x_m), 0.05);  // it settles after the beam (3.2 cm); a walk goes 2 m
}

}  // namespace
}  // namespace naowalk::loop
