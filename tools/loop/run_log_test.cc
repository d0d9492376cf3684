#include "tools/loop/run_log.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "sim/scene_from_pose.h"
#include "tools/loop/paper_controller.h"
#include "tools/loop/scenario.h"
#ifdef NAOWALK_HAVE_RENDER
#include "sim/render/font.h"
#endif

namespace naowalk::loop {
namespace {

const std::string kSource = NAOWALK_SOURCE_DIR;

// A forward walk of `seconds` as "naowalk walk --log --video" records it: the rows, the log's
// text, and the overlay the live video draws at every tick (RunLogWindow).
struct RecordedRun {
  std::shared_ptr<const sim::RobotModel> model;
  std::vector<RunLogRow> rows;
  std::string text;
  std::vector<sim::SceneOverlay> live_overlays;
};

RecordedRun RecordForwardWalk(double seconds) {
  RecordedRun run;
  run.model = std::make_shared<const sim::RobotModel>(sim::LoadRobotModel(kSource + "/models/nao_type0.urdf"));
  const Scenario scenario = LoadScenario(ScenarioPath(kSource + "/configs", "forward"));
  const walk::WalkParams params = LoadWalkParams(ParamsPath(scenario, kSource + "/configs"));
  PaperWalkController controller(*run.model, params);
  ClosedLoop closed_loop(run.model, sim::WorldConfig{});
  RunLogRecorder recorder;
  RunLogWindow window;
  run.text = RunLogHeader(*run.model);
  RunOptions options;
  options.seconds = seconds;
  options.on_tick = [&](const TickView& view) {
    RunLogRow row = recorder.Record(view);
    AppendRunLogLine(row, run.text);
    run.rows.push_back(row);
    window.Add(std::move(row));
    run.live_overlays.push_back(window.Overlay());
  };
  closed_loop.Run(ResolveParamsSteps(scenario, params), controller, options);
  return run;
}

void ExpectSameRow(const RunLogRow& a, const RunLogRow& b) {
  EXPECT_EQ(a.t_s, b.t_s);
  EXPECT_EQ(a.phase, b.phase);
  EXPECT_EQ(a.pelvis_ref, b.pelvis_ref);
  EXPECT_EQ(a.pelvis_est, b.pelvis_est);
  EXPECT_EQ(a.com_true_S, b.com_true_S);
  EXPECT_EQ(a.zmp_ref, b.zmp_ref);
  EXPECT_EQ(a.zmp_meas, b.zmp_meas);
  EXPECT_EQ(a.left_foot, b.left_foot);
  EXPECT_EQ(a.right_foot, b.right_foot);
  EXPECT_EQ(a.next_foothold, b.next_foothold);
  EXPECT_EQ(a.support_foot, b.support_foot);
  EXPECT_EQ(a.q_target_rad, b.q_target_rad);
  EXPECT_EQ(a.q_rad, b.q_rad);
  EXPECT_EQ(a.p_WT, b.p_WT);
  EXPECT_EQ(a.q_WT, b.q_WT);
}

void ExpectSameOverlay(const sim::SceneOverlay& a, const sim::SceneOverlay& b) {
  EXPECT_EQ(a.planned_footholds, b.planned_footholds);
  EXPECT_EQ(a.com_trace, b.com_trace);
  EXPECT_EQ(a.zmp_trace, b.zmp_trace);
  EXPECT_EQ(a.support_foot, b.support_foot);
  EXPECT_EQ(a.support_foot_p_W, b.support_foot_p_W);
  EXPECT_EQ(a.phase, b.phase);
  EXPECT_EQ(a.speed_x_mps, b.speed_x_mps);
}

// 6 s: past kRunLogTraceRows (5 s), so the live window has dropped rows the log still has.
TEST(RunLog, AWrittenLogReadsBackBitForBitAndDrawsTheLiveOverlayAtEveryTick) {
  const RecordedRun run = RecordForwardWalk(6.0);
  ASSERT_EQ(run.rows.size(), 300u);
  const std::vector<RunLogRow> read = ParseRunLog(run.text, "forward.csv", *run.model);
  ASSERT_EQ(read.size(), run.rows.size());
  for (size_t i = 0; i < read.size(); ++i) {
    SCOPED_TRACE("row " + std::to_string(i));
    EXPECT_EQ(read[i].line, static_cast<int>(i) + 2);
    ExpectSameRow(read[i], run.rows[i]);
  }
  // naowalk render's path: the whole log, row by row, against naowalk walk --video's window.
  const Eigen::Isometry3d T_WS = RunLogStartFrame(read.front());
  for (size_t i = 0; i < read.size(); ++i) {
    SCOPED_TRACE("tick " + std::to_string(i));
    const sim::SceneOverlay from_log = RunLogOverlay(read, i, T_WS);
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

TEST(RunLog, TheOverlayFollowsTheLoggedWalk) {
  const RecordedRun run = RecordForwardWalk(3.0);
  const std::vector<RunLogRow>& rows = run.rows;
  const Eigen::Isometry3d T_WS = RunLogStartFrame(rows.front());
  const size_t i = rows.size() - 1;
  const sim::SceneOverlay o = RunLogOverlay(rows, i, T_WS);
  // Speed: the torso's world-x difference over the last tick (the first row has none).
  EXPECT_EQ(o.speed_x_mps, (rows[i].p_WT[0] - rows[i - 1].p_WT[0]) / (rows[i].t_s - rows[i - 1].t_s));
  EXPECT_EQ(RunLogOverlay(rows, 0, T_WS).speed_x_mps, 0.0);
  EXPECT_EQ(o.phase, rows[i].phase);
  // The start frame puts the first row's COM (start frame) under the torso's world position:
  // the forward scenario starts at x = -10 facing +x.
  EXPECT_NEAR(T_WS.translation().x(), -10.0, 0.05);
  const sim::SceneOverlay first = RunLogOverlay(rows, 0, T_WS);
  EXPECT_NEAR(first.com_trace[0][0], rows[0].p_WT[0], 0.05);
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
  // Older logs without the next_* columns still read; they draw no next foothold.
  std::string old_text;
  for (size_t start = 0; start < run.text.size();) {
    const size_t end = run.text.find('\n', start);
    std::string line = run.text.substr(start, end - start);
    for (int k = 0; k < 3; ++k) line = line.substr(0, line.rfind(','));
    old_text += line + "\n";
    start = end + 1;
  }
  const std::vector<RunLogRow> old_rows = ParseRunLog(old_text, "old.csv", *run.model);
  ASSERT_EQ(old_rows.size(), run.rows.size());
  EXPECT_FALSE(old_rows[0].has_next_foothold);
  EXPECT_EQ(RunLogOverlay(old_rows, 0, RunLogStartFrame(old_rows[0])).planned_footholds.size(), 2u);
}

}  // namespace
}  // namespace naowalk::loop
