// The per-tick run log: what "naowalk walk --log" and "naowalk agent --log" write, what
// "naowalk render --log" draws and tools/scripts/plot.py walk plots. One schema, its writer, its reader
// and the overlays drawn from it, so that "walk --video" (live) and "render --log" (afterwards)
// draw the same overlay for the same tick.
//
// The file is CSV with a header line, one row per 0.02 s tick, every number written by
// common::FormatDouble (shortest text that reads back to the same double), so a row read back
// equals the row written bit for bit. Every position is in the world frame W (the simulation's,
// z up, ground at z = 0), so a log is drawn and plotted as it is. "True" values are naowalk
// walk's ground truth; naowalk agent logs what it knows instead (docs/agent.md). Columns:
//   t                                  time of the tick's perception (s)
//   phase                              walk phase (walk::ToString: Idle, SingleSupport, ...)
//   pelvis_ref_x/y, pelvis_est_x/y     the controller's pelvis (hip midpoint) reference and
//                                      estimate, W (m)
//   com_true_x/y                       true whole-body COM, W (m)
//   zmp_ref_x/y, zmp_meas_x/y          the controller's ZMP reference and measurement, W (m)
//   lfoot_x/y/yaw, rfoot_x/y/yaw       the controller's planned sole poses (the swing foot on
//                                      its trajectory), W (m, rad in [-pi, pi])
//   support                            support foot: -1 none, 0 left, 1 right
//   q_target_<joint>..., q_<joint>...  joint targets and measured angles, model order (rad)
//   torso_x/y/z, torso_qw/qx/qy/qz     true torso pose, W (m, unit quaternion)
//   next_x, next_y, next_yaw           the controller's next planned foothold, W (m, rad)
//   odom_to_world_x/y/yaw              X_WO, the pose of the controller's odometry frame O in
//                                      W this tick (m, rad): a controller value p_O logged as
//                                      p_W = X_WO (+) p_O, so X_WO^-1 (+) p_W recovers it
// The controller reports its plan in its own odometry frame O (for the paper's engine, walk/
// engine.h's W: the feet at its start), which drifts from the world as the feet slip and the
// heading wanders: 2.5 m after 6 s of the GA forward walk. Each tick's X_WO anchors that plan at
// the robot's true feet instead (RunLogRecorder): it puts the planned soles of the feet that
// stand, carrying load and on the ground in the plan, on the true ones, which forward
// kinematics gives from the torso pose and the measured joint angles (SoleKinematics), and
// holds while no foot stands. A foothold drawn from the log therefore lies where the foot will
// land, however far the odometry has drifted.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "sim/robot_model.h"
#include "sim/scene.h"
#include "tools/loop/closed_loop.h"
#include "walk/pose2d.h"

namespace naowalk::loop {

// One row, in the world frame W; the (x, y, yaw) triples are planar poses (m, m, rad), the
// pairs points (m).
struct RunLogRow {
  int line = 0;  // 1-based line in the file the row was read from (0: not read from a file)
  double t_s = 0.0;
  std::string phase;
  std::array<double, 2> pelvis_ref_W{}, pelvis_est_W{}, com_true_W{}, zmp_ref_W{}, zmp_meas_W{};
  std::array<double, 3> left_foot_W{}, right_foot_W{}, next_foothold_W{};
  int support_foot = -1;
  std::vector<double> q_target_rad, q_rad;         // model order of the actuated joints
  std::array<double, 3> p_WT{};                    // torso position in the world (m)
  std::array<double, 4> q_WT{1.0, 0.0, 0.0, 0.0};  // torso orientation (w, x, y, z)
  std::array<double, 3> X_WO{};                    // odometry frame in the world (odom_to_world_*)
};

// Traces (COM, ZMP) show the last 5 s at the log's 50 Hz.
inline constexpr size_t kRunLogTraceRows = 250;
// The HUD's forward speed is the torso's mean world-x velocity over this window (s): one tick's
// velocity swings by up to 28 % within a step of the GA forward walk; 1 s spans 9 steps.
inline constexpr double kRunLogSpeedWindowS = 1.0;

// ---- Anchoring the controller's plan ----

// The true sole poses of a robot from its torso pose and joint angles (forward kinematics).
// The sole of a foot is the bottom centre of its foot link's collision box (the walk engine's
// sole point, walk::LegGeometry::roll_to_sole); its pose on the ground is that point's (x, y)
// and the heading of the foot link's x axis.
class SoleKinematics {
 public:
  // Borrows `model`, which must outlive this. The foot links are sim::SensorConfig's defaults
  // ("lfoot", "rfoot"), the torso link its "torso". Throws std::invalid_argument naming the
  // model file if one of them is missing or a foot link has no box collision.
  explicit SoleKinematics(const sim::RobotModel& model);
  // [left, right] sole poses in the world for torso pose T_WT and actuated joint angles `q`
  // (model order, rad); yaw in [-pi, pi].
  std::array<geometry::Pose2d, 2> SolesInWorld(const Eigen::Isometry3d& T_WT, const std::vector<double>& q) const;

 private:
  const sim::RobotModel* model_;
  int torso_link_ = 0;
  std::array<int, 2> foot_link_{};
  std::array<Eigen::Vector3d, 2> p_FS_;  // sole point in each foot link frame (m)
};

// X_WO, the pose of a controller's odometry frame O in the world W for one tick, from the true
// soles [left, right] in W and the planned ones in O: X_WO = P_W (+) P_O^-1, so that
// X_WO (+) P_O = P_W, where P is the soles' weighted mean (positions, and headings as unit
// vectors) with `weight` [left, right] (not both 0). Weights (1, 0) put the planned left sole
// exactly on the true one; (1, 1) the planned feet's midpoint on the true feet's.
geometry::Pose2d OdometryToWorld(const std::array<geometry::Pose2d, 2>& soles_W, const geometry::Pose2d& left_O,
                                 const geometry::Pose2d& right_O, const std::array<double, 2>& weight);

// The weights [left, right] OdometryToWorld anchors a tick with: the normal force (N) of each
// foot that stands, that is, carries 5 N or more and is on the ground in the controller's plan
// (its support foot, or both feet for support_foot -1); 0 for the others. Both 0: no foot
// stands. Not the controller's support foot alone: at 0.8 m/s its phase turns to the next step
// while the new support foot is still 5-10 cm from its target, and the old one, still carrying
// the robot, already follows its swing trajectory in the plan.
std::array<double, 2> AnchorWeights(const std::array<double, 2>& normal_force_n, int support_foot);

// ---- Writer ----

// The header line (with its newline) for a robot model's actuated joints.
std::string RunLogHeader(const sim::RobotModel& model);
// One row as a CSV line, with its newline, appended to `out`.
void AppendRunLogLine(const RunLogRow& row, std::string& out);

// Turns the ticks of one run, in order, into rows: the true values as the view gives them, the
// controller's telemetry through that tick's X_WO. X_WO anchors the plan at the feet that
// stand: OdometryToWorld of the soles SoleKinematics finds at the view's torso pose and
// measured joint angles, with the AnchorWeights of the measured foot forces, because a loaded
// foot does not move. While no foot stands (flight, a tick or two per step of the fastest
// walks, or a step's first ticks before its foot lands) the last tick's X_WO holds; before any
// foot has stood, the controller's support foot anchors, or both feet alike. The same for
// naowalk's world and an agent's server: it needs no TickView::world.
class RunLogRecorder {
 public:
  // Borrows `model`, the run's robot, which must outlive this; throws as SoleKinematics.
  explicit RunLogRecorder(const sim::RobotModel& model);
  RunLogRow Record(const TickView& view);

 private:
  SoleKinematics soles_;
  bool have_anchor_ = false;
  geometry::Pose2d X_WO_;  // the last tick's anchor
};

// ---- Reader ----

// Reads a whole log. Strict: throws std::runtime_error naming the file, line and column for
// a missing file, a missing column (the joints' columns are those of `model`), a log from an
// older naowalk (no odom_to_world_* columns: its feet, pelvis and ZMP were in the odometry
// frame; one line saying to re-run the walk), a row of the wrong width, a value that is not a
// finite number, a support foot other than -1, 0 or 1, a torso quaternion that is not unit,
// times that do not increase, or a log without rows.
std::vector<RunLogRow> ReadRunLog(const std::string& path, const sim::RobotModel& model);
// The same for a log's text; `path` names it in messages.
std::vector<RunLogRow> ParseRunLog(const std::string& text, const std::string& path, const sim::RobotModel& model);

// ---- Overlays ----

// The torso pose of a row, T_WT.
Eigen::Isometry3d RunLogTorsoPose(const RunLogRow& row);

// The overlays of row `i` of `rows` (rows[0] need not be the run's first row, but must hold the
// kRunLogTraceRows rows up to i when there are that many), all in the world as logged: the
// planned feet and the next planned foothold, the COM and ZMP traces of the last
// kRunLogTraceRows rows, the support foot, the phase, and the forward speed: the torso's mean
// world-x velocity over the last kRunLogSpeedWindowS (over the rows there are before that
// much time has been logged; 0 for a single row).
sim::SceneOverlay RunLogOverlay(const std::vector<RunLogRow>& rows, size_t i);

// The rows a live run's overlay needs: the last kRunLogTraceRows at least, so a long run keeps
// a bounded window. Overlay() equals RunLogOverlay of the whole run at its last row.
class RunLogWindow {
 public:
  void Add(RunLogRow row);
  const RunLogRow& last() const { return rows_.back(); }
  sim::SceneOverlay Overlay() const;  // of the last row added; needs one row at least

 private:
  std::vector<RunLogRow> rows_;
};

}  // namespace naowalk::loop
