// The per-tick run log: what "naowalk walk --log" and "naowalk agent --log" write, what
// "naowalk render --log" draws and tools/plot.py walk plots. One schema, its writer, its reader
// and the overlays drawn from it, so that "walk --video" (live) and "render --log" (afterwards)
// draw the same overlay for the same tick.
//
// The file is CSV with a header line, one row per 0.02 s tick, every number written by
// common::FormatDouble (shortest text that reads back to the same double), so a row read back
// equals the row written bit for bit. Columns:
//   t                                  time of the tick's perception (s)
//   phase                              walk phase (walk::ToString: Idle, SingleSupport, ...)
//   pelvis_ref_x/y, pelvis_est_x/y     pelvis reference and estimate, odometry frame (m)
//   com_true_x/y                       true whole-body COM, start frame S (m)
//   zmp_ref_x/y, zmp_meas_x/y          ZMP reference and measurement, odometry frame (m)
//   lfoot_x/y/yaw, rfoot_x/y/yaw       feet, odometry frame (m, rad)
//   support                            support foot: -1 none, 0 left, 1 right
//   q_target_<joint>..., q_<joint>...  joint targets and measured angles, model order (rad)
//   torso_x/y/z, torso_qw/qx/qy/qz     true torso pose in the world (m, unit quaternion)
//   next_x, next_y, next_yaw           next planned foothold, odometry frame (m, rad)
// The start frame S is the torso's position on the ground and its yaw at the first tick; the
// controller's odometry frame starts there too, so S maps both into the world.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "sim/robot_model.h"
#include "sim/scene.h"
#include "tools/loop/closed_loop.h"

namespace naowalk::loop {

struct RunLogRow {
  int line = 0;  // 1-based line in the file the row was read from (0: not read from a file)
  double t_s = 0.0;
  std::string phase;
  std::array<double, 2> pelvis_ref{}, pelvis_est{}, com_true_S{}, zmp_ref{}, zmp_meas{};
  std::array<double, 3> left_foot{}, right_foot{}, next_foothold{};  // (x, y, yaw)
  bool has_next_foothold = true;                                     // false for logs written before the next_* columns
  int support_foot = -1;
  std::vector<double> q_target_rad, q_rad;         // model order of the actuated joints
  std::array<double, 3> p_WT{};                    // torso position in the world (m)
  std::array<double, 4> q_WT{1.0, 0.0, 0.0, 0.0};  // torso orientation (w, x, y, z)
};

// Traces (COM, ZMP) show the last 5 s at the log's 50 Hz.
inline constexpr size_t kRunLogTraceRows = 250;

// ---- Writer ----

// The header line (with its newline) for a robot model's actuated joints.
std::string RunLogHeader(const sim::RobotModel& model);
// One row as a CSV line, with its newline, appended to `out`.
void AppendRunLogLine(const RunLogRow& row, std::string& out);

// Turns the ticks of one run into rows; the first tick fixes the start frame.
class RunLogRecorder {
 public:
  RunLogRow Record(const TickView& view);

 private:
  bool have_start_ = false;
  Eigen::Isometry3d T_WS_ = Eigen::Isometry3d::Identity();
};

// ---- Reader ----

// Reads a whole log. Strict: throws std::runtime_error naming the file, line and column for
// a missing file, a missing column (the joints' columns are those of `model`), a row of the
// wrong width, a value that is not a finite number, a support foot other than -1, 0 or 1, a
// torso quaternion that is not unit, times that do not increase, or a log without rows. The
// next_* columns may be absent (older logs): the rows then have has_next_foothold false.
std::vector<RunLogRow> ReadRunLog(const std::string& path, const sim::RobotModel& model);
// The same for a log's text; `path` names it in messages.
std::vector<RunLogRow> ParseRunLog(const std::string& text, const std::string& path, const sim::RobotModel& model);

// ---- Overlays ----

// The start frame S of a run from its first row: torso position on the ground, yaw only.
Eigen::Isometry3d RunLogStartFrame(const RunLogRow& first);
// The torso pose of a row, T_WT.
Eigen::Isometry3d RunLogTorsoPose(const RunLogRow& row);

// The overlays of row `i` of `rows` (rows[0] need not be the run's first row, but must hold the
// kRunLogTraceRows rows up to i when there are that many): the feet and the next planned
// foothold, the COM and ZMP traces of the last kRunLogTraceRows rows, the support foot, the
// phase, and the forward speed, the world-x torso velocity by the difference to the row
// before (0 for the first). T_WS: RunLogStartFrame of the run's first row.
sim::SceneOverlay RunLogOverlay(const std::vector<RunLogRow>& rows, size_t i, const Eigen::Isometry3d& T_WS);

// The rows a live run's overlay needs: the first row (its start frame) and the last
// kRunLogTraceRows, so a long run keeps a bounded window. Overlay() equals RunLogOverlay of
// the whole run at its last row.
class RunLogWindow {
 public:
  void Add(RunLogRow row);
  const RunLogRow& last() const { return rows_.back(); }
  sim::SceneOverlay Overlay() const;  // of the last row added; needs one row at least

 private:
  Eigen::Isometry3d T_WS_ = Eigen::Isometry3d::Identity();
  std::vector<RunLogRow> rows_;
};

}  // namespace naowalk::loop
