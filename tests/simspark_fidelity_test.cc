// naowalk's default world held to the real SimSpark server's recordings (tests/data/simspark/,
// rcssserver3d 0.7.3, type 0, sync mode, no noise). The measured figures are printed so that
// the README's table can be checked against a run: ctest -R simspark_fidelity -V.
#include <gtest/gtest.h>

#include <cstdio>

#include "tools/loop/closed_loop.h"
#include "tools/loop/controller_registry.h"
#include "tools/loop/run_log.h"
#include "tools/loop/simspark_recording.h"
#include "tools/loop/walk_params_file.h"

namespace naowalk::loop {
namespace {

const std::string kRoot = NAOWALK_SOURCE_DIR;
const std::string kData = kRoot + "/tests/data/simspark/";

std::shared_ptr<const sim::RobotModel> Nao() {
  static auto model = std::make_shared<const sim::RobotModel>(sim::LoadRobotModel(kRoot + "/models/nao_type0.urdf"));
  return model;
}

const std::vector<JointMapEntry>& JointMap() {
  static const auto map = LoadJointMap(kRoot + "/models/nao_joint_map.csv");
  return map;
}

OpenLoopReplay Replay(const std::string& file, const sim::WorldConfig& config = sim::WorldConfig{}) {
  const OpenLoopReplay r = ReplayOpenLoop(LoadRecording(kData + file), Nao(), JointMap(), config);
  std::printf(
      "%s (%s timing): %d rows, leg angles RMS %.4f deg (max %.3f); landing peak %.1f vs %.1f N; settled foot-force "
      "sum RMS %.2f N, mean %.2f vs %.2f N\n",
      file.c_str(), sim::ToString(config.timing), r.rows_compared, r.leg_angle_rms_deg, r.leg_angle_max_error_deg,
      r.peak_foot_force_sum_n, r.recorded_peak_foot_force_sum_n, r.foot_force_sum_rms_n, r.foot_force_sum_mean_n,
      r.recorded_foot_force_sum_mean_n);
  return r;
}

WalkReplay Walk(const std::string& file, const std::string& params_file, bool compensation) {
  walk::WalkParams params = LoadWalkParams(kData + params_file);
  params.servo_kp_per_s = 40.0;
  params.servo_latency_compensation = compensation;
  const Scenario scenario = LoadScenario(kRoot + "/configs/scenarios/forward.yaml");
  const WalkReplay w = ReplayWalk(LoadRecording(kData + file), Nao(), JointMap(), params, scenario, sim::WorldConfig{});
  std::printf(
      "%s: fell %d at %.2f s (SimSpark %d at %.2f s), %.2f m (SimSpark %.2f m); first %.1f s: leg angles "
      "RMS %.2f deg, progress within %.3f m\n",
      file.c_str(), w.fell, w.fall_time_s, w.recorded_fell, w.recorded_fall_time_s, w.distance_x_m,
      w.recorded_distance_x_m, w.early_s, w.early_leg_angle_rms_deg, w.early_progress_max_error_m);
  return w;
}

// The servo squat (10 s, kp 5, recorded by another agent in SimSpark's own names and signs):
// the recorded velocities replayed open loop. Angles agree to the perceptors' 0.01 deg
// rounding, and the landing and the squat's foot forces to the recorded 2 decimals.
TEST(SimSparkFidelityTest, ServoSquatReplayFollowsTheServer) {
  const OpenLoopReplay r = Replay("servo_squat.csv");
  EXPECT_GT(r.rows_compared, 490);
  EXPECT_LT(r.leg_angle_rms_deg, 0.01);  // measured 0.0004
  EXPECT_LT(r.leg_angle_max_error_deg, 0.05);
  EXPECT_NEAR(r.peak_foot_force_sum_n, r.recorded_peak_foot_force_sum_n, 2.0);  // 213.6 vs 213.7 N
  EXPECT_LT(r.foot_force_sum_rms_n, 0.5);                                       // measured 0.00 N
  EXPECT_NEAR(r.foot_force_sum_mean_n, r.recorded_foot_force_sum_mean_n, 0.1);
}

// Standing after SimSpark's beam (a 5 cm drop) with the paper controller's pose held by a kp 40
// servo; the pulse file adds one cycle of 2 rad/s on HeadYaw.
TEST(SimSparkFidelityTest, StandReplaysFollowTheServer) {
  for (const char* file : {"stand.csv", "pulse_headyaw.csv"}) {
    SCOPED_TRACE(file);
    const OpenLoopReplay r = Replay(file);
    EXPECT_GT(r.rows_compared, 95);
    EXPECT_LT(r.leg_angle_rms_deg, 0.05);  // measured 0.009-0.011
    EXPECT_LT(r.leg_angle_max_error_deg, 0.5);
    EXPECT_NEAR(r.peak_foot_force_sum_n, r.recorded_peak_foot_force_sum_n, 3.0);  // 300.0 vs 299.8 N
    EXPECT_LT(r.foot_force_sum_rms_n, 0.5);                                       // measured 0.02 N
    EXPECT_NEAR(r.foot_force_sum_mean_n, 45.2, 0.1);
  }
}

// The same squat in the ideal timing (commands act a cycle early): the replay no longer follows
// the server, so the comparison above does see the timing.
TEST(SimSparkFidelityTest, IdealTimingDoesNotFollowTheServer) {
  sim::WorldConfig ideal;
  ideal.timing = sim::Timing::kIdeal;
  ideal.servo.kp_per_s = 0.0;  // the recorded velocities alone, a cycle early
  const OpenLoopReplay r = Replay("servo_squat.csv", ideal);
  EXPECT_GT(r.leg_angle_rms_deg, 0.1);
  EXPECT_GT(r.leg_angle_max_error_deg, 1.0);
}

// The paper's controller closing the loop, hand-tuned parameters, kp 40 and no latency
// compensation: SimSpark's robot fell at 2.68 s; naowalk's must fall within 0.3 s of it, after
// tracking it over the first 1.5 s.
TEST(SimSparkFidelityTest, HandTunedWalkWithoutCompensationFallsWhereTheServerFalls) {
  const WalkReplay w = Walk("walk_hand_kp40.csv", "walk_hand_params.yaml", false);
  ASSERT_TRUE(w.recorded_fell);
  EXPECT_NEAR(w.recorded_fall_time_s, 2.68, 1e-9);
  EXPECT_TRUE(w.fell);
  EXPECT_NEAR(w.fall_time_s, w.recorded_fall_time_s, 0.3);  // measured 2.54 s
  EXPECT_LT(w.early_leg_angle_rms_deg, 2.7);
  EXPECT_LT(w.early_progress_max_error_m, 0.08);
}

// The GA's parameters with latency compensation: SimSpark's robot walked 7.19 m in 10 s;
// naowalk's must walk within 5% of it without falling.
TEST(SimSparkFidelityTest, GaWalkWithCompensationCoversTheServersDistance) {
  const WalkReplay w = Walk("walk_ga_comp_kp40.csv", "walk_ga_params.yaml", true);
  ASSERT_FALSE(w.recorded_fell);
  EXPECT_NEAR(w.recorded_distance_x_m, 7.19, 0.005);
  EXPECT_FALSE(w.fell);
  EXPECT_NEAR(w.distance_x_m, w.recorded_distance_x_m, 0.05 * w.recorded_distance_x_m);  // measured 7.27 m
  EXPECT_LT(w.early_leg_angle_rms_deg, 2.7);
  EXPECT_LT(w.early_progress_max_error_m, 0.08);
}

// A recording that is not one gives a clear error.
TEST(SimSparkFidelityTest, BadRecordingsAreClearErrors) {
  EXPECT_THROW(LoadRecording(kData + "no_such.csv"), sim::ConfigError);
  const std::string ragged = testing::TempDir() + "/ragged.csv";
  {
    std::FILE* f = std::fopen(ragged.c_str(), "w");
    std::fputs("a,b,c\n1,2,3\n1,2\n4,5,6\n", f);
    std::fclose(f);
  }
  try {
    LoadRecording(ragged);
    FAIL() << "a ragged row was accepted";
  } catch (const sim::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("ragged.csv:3: expected 3 cells, got 2"), std::string::npos) << e.what();
  }
}

// A gait with flight phases and impacts: the shipped run policy on the real server
// (run_type0_server.csv: naowalk agent --scenario run --policy configs/policies/run_type0.yaml
// --log, the trainer placing the robot; its phase column is the feet's perceived contact) and in
// naowalk's world from the same start without noise. A run is chaotic in its heading (as every
// walk is), so the test holds what a run is made of: the share of cycles in flight and on each
// foot, the torso's height, the distance and that neither falls.
TEST(SimSparkFidelityTest, TheRunPolicyRunsAsOnTheServer) {
  const std::vector<RunLogRow> server = ReadRunLog(kData + "run_type0_server.csv", *Nao());
  const walk::WalkParams params = LoadWalkParams(kRoot + "/configs/walk_forward_ga.yaml");
  const Scenario scenario = ResolveParamsSteps(LoadScenario(ScenarioPath(kRoot + "/configs", "run")), params);
  const auto policy = std::make_shared<const MlpPolicy>(MlpPolicy::Load(kRoot + "/configs/policies/run_type0.yaml"));
  const std::unique_ptr<Controller> run = MakeController("paper", *Nao(), params, policy);
  std::vector<RunLogRow> naowalk;
  RunLogRecorder recorder(*Nao());
  RunOptions options;
  options.seed = 0;
  options.on_tick = [&](const TickView& view) { naowalk.push_back(recorder.Record(view)); };
  const RunSummary summary = ClosedLoop(Nao(), sim::WorldConfig{}).Run(scenario, *run, options);
  ASSERT_FALSE(summary.fell);
  ASSERT_EQ(server.size(), naowalk.size());

  struct Gait {
    double flight = 0, single = 0, z_mean_m = 0, distance_m = 0;
  };
  auto gait_of = [](const std::vector<RunLogRow>& rows) {
    Gait g;
    for (const RunLogRow& r : rows) {
      g.flight += r.phase == "flight" ? 1.0 / rows.size() : 0.0;
      g.single += (r.phase == "left" || r.phase == "right") ? 1.0 / rows.size() : 0.0;
      g.z_mean_m += r.p_WT[2] / rows.size();
    }
    g.distance_m = rows.back().p_WT[0] - rows.front().p_WT[0];
    return g;
  };
  const Gait s = gait_of(server), n = gait_of(naowalk);
  std::printf(
      "run: flight %.3f vs %.3f of the cycles, single support %.3f vs %.3f, torso height %.4f vs %.4f m, "
      "distance %.3f vs %.3f m (naowalk vs server)\n",
      n.flight, s.flight, n.single, s.single, n.z_mean_m, s.z_mean_m, n.distance_m, s.distance_m);
  EXPECT_GT(s.flight, 0.1);  // it is a run on the server
  EXPECT_NEAR(n.flight, s.flight, 0.05);
  EXPECT_NEAR(n.single, s.single, 0.05);
  EXPECT_NEAR(n.z_mean_m, s.z_mean_m, 0.005);
  EXPECT_NEAR(n.distance_m, s.distance_m, 0.1 * s.distance_m);
  for (const RunLogRow& r : server) ASSERT_GT(r.p_WT[2], 0.25) << "the server's run fell at t = " << r.t_s;
}

}  // namespace
}  // namespace naowalk::loop
