#include "tools/loop/run_log.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "sim/scene_from_pose.h"
#include "tools/loop/paper_controller.h"
#include "tools/loop/scenario.h"
#include "tools/loop/walk_params_file.h"
#include "walk/leg_kinematics.h"
#ifdef NAOWALK_HAVE_RENDER
#include "sim/render/font.h"
#endif

namespace naowalk::loop {
namespace {

const std::string kSource = NAOWALK_SOURCE_DIR;

// A forward walk of `seconds` (the GA parameters of configs/walk_forward_ga.yaml, from x = -10)
// as "naowalk walk --scenario forward --params configs/walk_forward_ga.yaml --log --video"
// records it: the rows, the log's text, the overlay the live video draws at every tick
// (RunLogWindow), and per tick what the recorder never sees: the world's own sole poses (the
// physics bodies' foot link poses T_WF and the engine's sole point in them), the foot forces and
// the true hip midpoint (the torso pose and the hip joints' origins).
struct RecordedRun {
  std::shared_ptr<const sim::RobotModel> model;
  std::vector<RunLogRow> rows;
  std::string text;
  std::vector<sim::SceneOverlay> live_overlays;
  std::vector<std::array<std::array<double, 3>, 2>> true_soles_W;  // [left, right] (x, y, yaw)
  std::vector<std::array<double, 2>> normal_force_n;               // [left, right], as sensed
  std::vector<Eigen::Vector3d> p_W_hip_mid;
};

RecordedRun RecordForwardWalk(double seconds) {
  RecordedRun run;
  run.model = std::make_shared<const sim::RobotModel>(sim::LoadRobotModel(kSource + "/models/nao_type0.urdf"));
  const Scenario scenario = LoadScenario(ScenarioPath(kSource + "/configs", "forward"));
  const walk::WalkParams params = LoadWalkParams(kSource + "/configs/walk_forward_ga.yaml");
  PaperWalkController controller(*run.model, params);
  ClosedLoop closed_loop(run.model, sim::WorldConfig{});
  RunLogRecorder recorder(*run.model);
  RunLogWindow window;
  run.text = RunLogHeader(*run.model);
  const Eigen::Vector3d p_FS = walk::LegGeometry::ForRobotType(0).roll_to_sole;
  const Eigen::Vector3d p_T_hip_mid =
      0.5 * (run.model->joints[static_cast<size_t>(run.model->FindJoint("LHipYawPitch"))].T_PJ.translation() +
             run.model->joints[static_cast<size_t>(run.model->FindJoint("RHipYawPitch"))].T_PJ.translation());
  RunOptions options;
  options.seconds = seconds;
  options.on_tick = [&](const TickView& view) {
    RunLogRow row = recorder.Record(view);
    AppendRunLogLine(row, run.text);
    run.rows.push_back(row);
    window.Add(std::move(row));
    run.live_overlays.push_back(window.Overlay());
    std::array<std::array<double, 3>, 2> soles;
    for (size_t side = 0; side < 2; ++side) {
      const Eigen::Isometry3d& T_WF = view.truth.T_WF[side];
      const Eigen::Vector3d p_WS = T_WF * p_FS;
      soles[side] = {p_WS.x(), p_WS.y(), std::atan2(T_WF.linear()(1, 0), T_WF.linear()(0, 0))};
    }
    run.true_soles_W.push_back(soles);
    run.normal_force_n.push_back({view.sensors.feet[0].force_F.z(), view.sensors.feet[1].force_F.z()});
    run.p_W_hip_mid.push_back(view.truth.T_WT * p_T_hip_mid);
  };
  closed_loop.Run(ResolveParamsSteps(scenario, params), controller, options);
  return run;
}

// One recording shared by the tests that only read it: 6 s, past kRunLogTraceRows (5 s), so
// the live window has dropped rows the log still has, and past 4 s, late enough for the
// odometry to have drifted from the world by metres.
const RecordedRun& ForwardWalk() {
  static const RecordedRun run = RecordForwardWalk(6.0);
  return run;
}

// Forward kinematics of the measured angles against the physics bodies: ODE's joints give a
// little under load and the angles are rounded to SimSpark's 0.01 degree. Measured on this
// walk: up to 6.4 mm (a swinging foot), 4 mm (a support foot) and 3 mrad.
constexpr double kFkToleranceM = 0.01;
constexpr double kFkToleranceRad = 0.01;

double Distance2d(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1]);
}

void ExpectSameRow(const RunLogRow& a, const RunLogRow& b) {
  EXPECT_EQ(a.t_s, b.t_s);
  EXPECT_EQ(a.phase, b.phase);
  EXPECT_EQ(a.pelvis_ref_W, b.pelvis_ref_W);
  EXPECT_EQ(a.pelvis_est_W, b.pelvis_est_W);
  EXPECT_EQ(a.com_true_W, b.com_true_W);
  EXPECT_EQ(a.zmp_ref_W, b.zmp_ref_W);
  EXPECT_EQ(a.zmp_meas_W, b.zmp_meas_W);
  EXPECT_EQ(a.left_foot_W, b.left_foot_W);
  EXPECT_EQ(a.right_foot_W, b.right_foot_W);
  EXPECT_EQ(a.next_foothold_W, b.next_foothold_W);
  EXPECT_EQ(a.support_foot, b.support_foot);
  EXPECT_EQ(a.q_target_rad, b.q_target_rad);
  EXPECT_EQ(a.q_rad, b.q_rad);
  EXPECT_EQ(a.p_WT, b.p_WT);
  EXPECT_EQ(a.q_WT, b.q_WT);
  EXPECT_EQ(a.X_WO, b.X_WO);
}

void ExpectSameOverlay(const sim::SceneOverlay& a, const sim::SceneOverlay& b) {
  EXPECT_EQ(a.planned_footholds, b.planned_footholds);
  EXPECT_EQ(a.com_trace, b.com_trace);
  EXPECT_EQ(a.zmp_trace, b.zmp_trace);
  EXPECT_EQ(a.support_foot, b.support_foot);
  EXPECT_EQ(a.support_foot_p_W, b.support_foot_p_W);
  EXPECT_EQ(a.phase, b.phase);
  EXPECT_EQ(a.speed_x_mps, b.speed_x_mps);
  EXPECT_EQ(a.speed_window_s, b.speed_window_s);
}

TEST(RunLog, AWrittenLogReadsBackBitForBitAndDrawsTheLiveOverlayAtEveryTick) {
  const RecordedRun& run = ForwardWalk();
  ASSERT_EQ(run.rows.size(), 300u);
  const std::vector<RunLogRow> read = ParseRunLog(run.text, "forward.csv", *run.model);
  ASSERT_EQ(read.size(), run.rows.size());
  for (size_t i = 0; i < read.size(); ++i) {
    SCOPED_TRACE("row " + std::to_string(i));
    EXPECT_EQ(read[i].line, static_cast<int>(i) + 2);
    ExpectSameRow(read[i], run.rows[i]);
  }
  // naowalk render's path: the whole log, row by row, against naowalk walk --video's window.
  for (size_t i = 0; i < read.size(); ++i) {
    SCOPED_TRACE("tick " + std::to_string(i));
    const sim::SceneOverlay from_log = RunLogOverlay(read, i);
    ExpectSameOverlay(from_log, run.live_overlays[i]);
    EXPECT_EQ(from_log.com_trace.size(), std::min(i + 1, kRunLogTraceRows));
    EXPECT_EQ(from_log.planned_footholds.size(), 3u);  // both feet and the next foothold
#ifdef NAOWALK_HAVE_RENDER
    // The HUD text the renderer draws from each.
    sim::SceneSnapshot live =
        sim::SceneFromPose(*run.model, RunLogTorsoPose(run.rows[i]), run.rows[i].q_rad, run.rows[i].t_s);
    live.overlay = run.live_overlays[i];
    sim::SceneSnapshot rendered = sim::SceneFromPose(*run.model, RunLogTorsoPose(read[i]), read[i].q_rad, read[i].t_s);
    rendered.overlay = from_log;
    EXPECT_EQ(render::HudText(live), render::HudText(rendered));
#endif
  }
}

// X_WO (+) P_O = P_W for the sole it anchors at: an identity, checked for a transform with a
// turn of more than pi so the yaw wraps.
TEST(RunLog, OdometryToWorldPutsThePlannedSupportSoleOnTheTrueOne) {
  constexpr double kRoundingM = 1e-12;  // a few compositions of O(10 m) values
  const geometry::Pose2d X_WO{-9.3, 0.4, 3.5};
  const geometry::Pose2d left_O{1.2, 0.05, 0.3}, right_O{1.0, -0.06, 0.25};
  // The true right sole 2 cm off the plan relative to the left one: only the support sole fits.
  const std::array<geometry::Pose2d, 2> soles_W{geometry::Compose(X_WO, left_O),
                                                geometry::Compose(X_WO, {1.0, -0.04, 0.25})};
  auto expect_pose = [&](const geometry::Pose2d& a, const geometry::Pose2d& b, double tolerance_m) {
    EXPECT_NEAR(a.x_m, b.x_m, tolerance_m);
    EXPECT_NEAR(a.y_m, b.y_m, tolerance_m);
    EXPECT_NEAR(geometry::WrapAngle(a.yaw_rad - b.yaw_rad), 0.0, kRoundingM);
  };
  const geometry::Pose2d left_anchor = OdometryToWorld(soles_W, left_O, right_O, {1.0, 0.0});
  expect_pose(left_anchor, X_WO, kRoundingM);
  expect_pose(geometry::Compose(left_anchor, left_O), soles_W[0], kRoundingM);
  const geometry::Pose2d right_anchor = OdometryToWorld(soles_W, left_O, right_O, {0.0, 1.0});
  expect_pose(geometry::Compose(right_anchor, right_O), soles_W[1], kRoundingM);
  EXPECT_GT(std::hypot(right_anchor.x_m - X_WO.x_m, right_anchor.y_m - X_WO.y_m), 0.015);
  // Double support: the midpoints meet, each sole is off by half the 2 cm disagreement.
  const geometry::Pose2d both = OdometryToWorld(soles_W, left_O, right_O, {1.0, 1.0});
  const geometry::Pose2d left_W = geometry::Compose(both, left_O), right_W = geometry::Compose(both, right_O);
  EXPECT_NEAR(0.5 * (left_W.x_m + right_W.x_m), 0.5 * (soles_W[0].x_m + soles_W[1].x_m), kRoundingM);
  EXPECT_NEAR(0.5 * (left_W.y_m + right_W.y_m), 0.5 * (soles_W[0].y_m + soles_W[1].y_m), kRoundingM);
  EXPECT_NEAR(std::hypot(left_W.x_m - soles_W[0].x_m, left_W.y_m - soles_W[0].y_m), 0.01, 1e-3);
}

// A foot stands when it carries 5 N or more and the plan has it on the ground.
TEST(RunLog, AFootAnchorsWhenItCarriesLoadAndThePlanHasItOnTheGround) {
  using W = std::array<double, 2>;
  EXPECT_EQ(AnchorWeights({200.0, 0.0}, 0), (W{200.0, 0.0}));
  // The old support foot still carries the robot, but the plan already swings it.
  EXPECT_EQ(AnchorWeights({200.0, 0.0}, 1), (W{0.0, 0.0}));
  // The new support foot touches down; the old one is swung in the plan.
  EXPECT_EQ(AnchorWeights({150.0, 30.0}, 1), (W{0.0, 30.0}));
  EXPECT_EQ(AnchorWeights({4.0, 30.0}, 0), (W{0.0, 0.0}));  // 4 N: touching, maybe sliding
  // Double support or standing: both feet, by their load; a negative reading is no load.
  EXPECT_EQ(AnchorWeights({20.0, 25.0}, -1), (W{20.0, 25.0}));
  EXPECT_EQ(AnchorWeights({-1.0, 25.0}, -1), (W{0.0, 25.0}));
}

// Forward kinematics from the logged torso pose and measured angles against the physics
// bodies' own foot poses: two methods that must agree.
TEST(RunLog, SoleKinematicsFromTheLoggedPoseFindsTheWorldsSoles) {
  const RecordedRun& run = ForwardWalk();
  const SoleKinematics kinematics(*run.model);
  double worst_m = 0.0, worst_rad = 0.0;
  for (size_t i = 0; i < run.rows.size(); ++i) {
    const std::array<geometry::Pose2d, 2> soles =
        kinematics.SolesInWorld(RunLogTorsoPose(run.rows[i]), run.rows[i].q_rad);
    for (size_t side = 0; side < 2; ++side) {
      const std::array<double, 3>& truth = run.true_soles_W[i][side];
      const double error_m = Distance2d({soles[side].x_m, soles[side].y_m, 0.0}, truth);
      const double error_rad = std::abs(geometry::WrapAngle(soles[side].yaw_rad - truth[2]));
      EXPECT_LT(error_m, kFkToleranceM) << "tick " << i << " side " << side;
      EXPECT_LT(error_rad, kFkToleranceRad) << "tick " << i << " side " << side;
      worst_m = std::max(worst_m, error_m);
      worst_rad = std::max(worst_rad, error_rad);
    }
  }
  std::printf("sole FK vs world: worst %.5f m, %.5f rad\n", worst_m, worst_rad);
}

// The point of the world-frame log: the next foothold as logged at the last tick of each single
// support is where that swing foot then stands, late in the walk as early. (The old log mapped
// the odometry through the start frame: its footholds ran ahead of the feet by the odometry's
// drift, decimetres after a few seconds.)
TEST(RunLog, TheLoggedNextFootholdIsWhereTheSwingFootLands) {
  // The foot lands short of its plan, 1.8 cm on average: the 0.1 s step ends while the lagging
  // servos still bring it there. Measured on this walk: 2.0 cm on average, 5.5 cm at worst.
  constexpr double kLandingToleranceM = 0.07;
  constexpr double kMeanLandingToleranceM = 0.03;
  // The foot touches down and settles within this many ticks after the support switches.
  constexpr size_t kTicksAfterTouchdown = 3;
  const RecordedRun& run = ForwardWalk();
  const std::vector<RunLogRow>& rows = run.rows;
  int steps = 0, late_steps = 0;
  double worst_m = 0.0, sum_m = 0.0;
  for (size_t i = 0; i + kTicksAfterTouchdown < rows.size(); ++i) {
    // The last tick of a single support: the next tick has the other support foot or none
    // (this walk has no double support, t_ds_s = 0).
    if (rows[i].support_foot < 0 || rows[i + 1].support_foot == rows[i].support_foot) continue;
    const size_t swing = static_cast<size_t>(1 - rows[i].support_foot);
    const double error_m = Distance2d(rows[i].next_foothold_W, run.true_soles_W[i + kTicksAfterTouchdown][swing]);
    EXPECT_LT(error_m, kLandingToleranceM) << "step ending at t = " << rows[i].t_s << " s";
    worst_m = std::max(worst_m, error_m);
    sum_m += error_m;
    ++steps;
    if (rows[i].t_s > 4.0) ++late_steps;
  }
  ASSERT_GT(steps, 0);
  std::printf("next foothold vs landing: %d steps, mean %.4f m, worst %.4f m\n", steps, sum_m / steps, worst_m);
  EXPECT_LT(sum_m / steps, kMeanLandingToleranceM);
  EXPECT_GE(steps, 40);  // about 9 steps a second
  EXPECT_GE(late_steps, 15);
}

// The logged feet and pelvis estimate stay on the robot at every tick: a foot that stands
// (AnchorWeights) is drawn on its true sole, the pelvis estimate lies on the true hip midpoint
// to the estimator's error, and the anchor holds still from tick to tick, also in the ticks
// after the phase has turned to the next step before that step's foot lands.
TEST(RunLog, TheLoggedPlanStaysOnTheRobot) {
  // The controller's Kalman estimate of the pelvis runs 2-4 cm ahead of the true hip midpoint
  // in single support. Measured on this walk: 3.1 cm on average, 7.2 cm at worst.
  constexpr double kMeanPelvisToleranceM = 0.04;
  constexpr double kPelvisToleranceM = 0.09;
  // How far the anchor moves a point at the robot from one tick to the next, on average: it
  // moves when a foot lands off its plan (2 cm a step). Measured 3.8 mm; anchored at the
  // controller's support foot alone, which is in the air for the first ticks of each step,
  // 16 mm (the drawn plan shakes by 5-9 cm back and forth at every step).
  constexpr double kMeanAnchorMotionM = 0.008;
  const RecordedRun& run = ForwardWalk();
  double worst_foot_m = 0.0, worst_pelvis_m = 0.0, sum_pelvis_m = 0.0;
  int standing = 0;
  for (size_t i = 0; i < run.rows.size(); ++i) {
    const RunLogRow& r = run.rows[i];
    const std::array<double, 2> weight = AnchorWeights(run.normal_force_n[i], r.support_foot);
    for (size_t side = 0; side < 2; ++side) {
      if (weight[side] == 0.0) continue;
      const double foot_m = Distance2d(side == 0 ? r.left_foot_W : r.right_foot_W, run.true_soles_W[i][side]);
      EXPECT_LT(foot_m, kFkToleranceM) << "t = " << r.t_s << " side " << side;
      worst_foot_m = std::max(worst_foot_m, foot_m);
      ++standing;
    }
    const double pelvis_m =
        std::hypot(r.pelvis_est_W[0] - run.p_W_hip_mid[i].x(), r.pelvis_est_W[1] - run.p_W_hip_mid[i].y());
    EXPECT_LT(pelvis_m, kPelvisToleranceM) << "t = " << r.t_s;
    worst_pelvis_m = std::max(worst_pelvis_m, pelvis_m);
    sum_pelvis_m += pelvis_m;
  }
  const double mean_pelvis_m = sum_pelvis_m / static_cast<double>(run.rows.size());
  EXPECT_LT(mean_pelvis_m, kMeanPelvisToleranceM);
  double sum_motion_m = 0.0;
  for (size_t i = 1; i < run.rows.size(); ++i) {
    const auto& before = run.rows[i - 1].X_WO;
    const auto& now = run.rows[i].X_WO;
    const geometry::Pose2d p_O =
        geometry::Relative({now[0], now[1], now[2]}, {run.rows[i].pelvis_est_W[0], run.rows[i].pelvis_est_W[1], 0.0});
    const geometry::Pose2d p_before = geometry::Compose({before[0], before[1], before[2]}, p_O);
    sum_motion_m += std::hypot(p_before.x_m - run.rows[i].pelvis_est_W[0], p_before.y_m - run.rows[i].pelvis_est_W[1]);
  }
  const double mean_motion_m = sum_motion_m / static_cast<double>(run.rows.size() - 1);
  EXPECT_LT(mean_motion_m, kMeanAnchorMotionM);
  EXPECT_GT(standing, static_cast<int>(run.rows.size()) / 2);
  // The odometry has drifted from the world: the last pelvis estimate, put in the world
  // through the first tick's anchor (as the old log's fixed start frame did), is far off.
  const RunLogRow& first = run.rows.front();
  const RunLogRow& last = run.rows.back();
  const geometry::Pose2d pelvis_O =
      geometry::Relative({last.X_WO[0], last.X_WO[1], last.X_WO[2]}, {last.pelvis_est_W[0], last.pelvis_est_W[1], 0.0});
  const geometry::Pose2d via_start = geometry::Compose({first.X_WO[0], first.X_WO[1], first.X_WO[2]}, pelvis_O);
  const double drift_m =
      std::hypot(via_start.x_m - run.p_W_hip_mid.back().x(), via_start.y_m - run.p_W_hip_mid.back().y());
  std::printf(
      "standing foot vs true sole: worst %.4f m; pelvis estimate vs true hip midpoint: mean %.4f m, worst %.4f m; "
      "anchor motion per tick: mean %.4f m; through the start frame at %.1f s: %.3f m\n",
      worst_foot_m, mean_pelvis_m, worst_pelvis_m, mean_motion_m, last.t_s, drift_m);
  EXPECT_GT(drift_m, 3 * kPelvisToleranceM);
}

// The HUD speed is the mean over kRunLogSpeedWindowS: on the steady part of the walk it is the
// run's mean speed there, where one tick's velocity swings with every step.
TEST(RunLog, TheHudSpeedIsTheMeanOverTheLastSecond) {
  constexpr double kSteadyFromS = 3.0;  // the walk has reached its speed by 2 s
  // Relative. The walk's speed itself varies from one second to the next: measured up to 5.6 %
  // on this walk, where one tick's velocity is up to 28 % off.
  constexpr double kSpeedTolerance = 0.08;
  const RecordedRun& run = ForwardWalk();
  const std::vector<RunLogRow>& rows = run.rows;
  size_t steady = 0;
  while (rows[steady].t_s < kSteadyFromS - kRunLogSpeedWindowS - 1e-9) ++steady;
  const double mean_mps = (rows.back().p_WT[0] - rows[steady].p_WT[0]) / (rows.back().t_s - rows[steady].t_s);
  double worst = 0.0, worst_one_tick = 0.0;
  for (size_t i = 1; i < rows.size(); ++i) {
    const sim::SceneOverlay o = RunLogOverlay(rows, i);
    EXPECT_EQ(o.speed_window_s, kRunLogSpeedWindowS);
    if (rows[i].t_s < kSteadyFromS) continue;
    const double relative = std::abs(o.speed_x_mps - mean_mps) / mean_mps;
    EXPECT_LT(relative, kSpeedTolerance) << "t = " << rows[i].t_s;
    worst = std::max(worst, relative);
    const double one_tick = (rows[i].p_WT[0] - rows[i - 1].p_WT[0]) / (rows[i].t_s - rows[i - 1].t_s);
    worst_one_tick = std::max(worst_one_tick, std::abs(one_tick - mean_mps) / mean_mps);
  }
  std::printf("HUD speed vs mean %.4f m/s: worst %.4f relative (one tick's velocity: %.4f)\n", mean_mps, worst,
              worst_one_tick);
  EXPECT_GT(worst_one_tick, 2 * kSpeedTolerance);  // why the HUD does not show it
  // The window: from the row 1 s back (50 rows at 50 Hz), or from the first row before then.
  const size_t i = rows.size() - 1;
  EXPECT_EQ(RunLogOverlay(rows, i).speed_x_mps,
            (rows[i].p_WT[0] - rows[i - 50].p_WT[0]) / (rows[i].t_s - rows[i - 50].t_s));
  EXPECT_EQ(RunLogOverlay(rows, 10).speed_x_mps, (rows[10].p_WT[0] - rows[0].p_WT[0]) / (rows[10].t_s - rows[0].t_s));
  EXPECT_EQ(RunLogOverlay(rows, 0).speed_x_mps, 0.0);
}

TEST(RunLog, TheOverlayIsTheLoggedWorldFrameValues) {
  const RecordedRun& run = ForwardWalk();
  const std::vector<RunLogRow>& rows = run.rows;
  const size_t i = rows.size() - 1;
  const sim::SceneOverlay o = RunLogOverlay(rows, i);
  EXPECT_EQ(o.phase, rows[i].phase);
  EXPECT_EQ(o.planned_footholds[0], rows[i].left_foot_W);
  EXPECT_EQ(o.planned_footholds[2], rows[i].next_foothold_W);
  EXPECT_EQ(o.zmp_trace.back()[0], rows[i].zmp_meas_W[0]);
  // The forward scenario starts at x = -10: the overlay is there, not at the odometry's origin.
  const sim::SceneOverlay first = RunLogOverlay(rows, 0);
  EXPECT_NEAR(first.com_trace[0][0], -10.0, 0.05);
  EXPECT_LT(Distance2d(first.planned_footholds[0], run.true_soles_W[0][0]), kFkToleranceM);
  EXPECT_EQ(first.com_trace[0][2], 0.002);
}

TEST(RunLog, ReaderNamesTheFileLineAndColumnOfBadInput) {
  const RecordedRun run = RecordForwardWalk(0.1);
  const std::string header = run.text.substr(0, run.text.find('\n') + 1);
  auto error = [&](const std::string& text) {
    try {
      ParseRunLog(text, "L.csv", *run.model);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error(""), "L.csv:1: expected a header line, got an empty file");
  EXPECT_EQ(error(header), "L.csv:2: expected at least one row after the header, got none");
  EXPECT_EQ(error("t,phase\n1,Idle\n").rfind("L.csv:1: expected a column \"pelvis_ref_x\" in the header", 0), 0u);
  std::string second_row = run.text.substr(header.size());
  second_row = second_row.substr(0, second_row.find('\n') + 1);
  EXPECT_EQ(error(header + second_row + second_row).find("L.csv:3: column 1 (t): expected a time after"), 0u);
  std::string bad = second_row;
  bad.replace(bad.find(','), 1, ",x");  // the phase gains a character, still text
  EXPECT_EQ(error(header + bad), "no error");
  const std::string torn = second_row.substr(0, second_row.rfind(',')) + "\n";
  EXPECT_EQ(error(header + torn).find("L.csv:2: expected "), 0u);
}

// A log of the previous format (the same columns without odom_to_world_*, its feet, pelvis and
// ZMP in the odometry frame) is refused in one line rather than drawn in the wrong place.
TEST(RunLog, AnOlderLogIsRefusedWithOneLineSayingToReRunTheWalk) {
  const RecordedRun run = RecordForwardWalk(0.1);
  std::string old_text;
  for (size_t start = 0; start < run.text.size();) {
    const size_t end = run.text.find('\n', start);
    std::string line = run.text.substr(start, end - start);
    for (int k = 0; k < 3; ++k) line = line.substr(0, line.rfind(','));
    old_text += line + "\n";
    start = end + 1;
  }
  ASSERT_EQ(old_text.substr(0, old_text.find('\n')).rfind(",next_yaw"), old_text.find('\n') - 9);
  try {
    ParseRunLog(old_text, "old.csv", *run.model);
    ADD_FAILURE() << "an older log read without error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              "old.csv:1: expected a run log with world-frame columns (odom_to_world_x, ...), got one written by an "
              "older naowalk (feet, pelvis and ZMP in the odometry frame): re-run the walk with --log");
  }
}

}  // namespace
}  // namespace naowalk::loop
