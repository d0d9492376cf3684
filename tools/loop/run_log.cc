#include "tools/loop/run_log.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "sim/input_file.h"
#include "tools/common/summary.h"

namespace naowalk::loop {
namespace {

using common::FormatDouble;

// A logged torso quaternion is unit to 1e-15; anything further off is not a rotation.
constexpr double kQuaternionNormTolerance = 1e-6;
// Log times are multiples of 0.02 s up to rounding far below this; a row exactly one speed
// window back belongs to the window.
constexpr double kTimeSlackS = 1e-9;
// Heights the overlays are drawn at above the ground (m): traces, then the support marker.
constexpr double kTraceLiftM = 0.002;
constexpr double kSupportLiftM = 0.001;
// A foot with less normal force than this (N; the Nao weighs 45 N) may be sliding: it does not
// anchor the plan.
constexpr double kMinStandingForceN = 5.0;

// The columns before the joints and after them, in file order.
constexpr const char* kLeadColumns[] = {
    "t",          "phase",     "pelvis_ref_x", "pelvis_ref_y", "pelvis_est_x", "pelvis_est_y", "com_true_x",
    "com_true_y", "zmp_ref_x", "zmp_ref_y",    "zmp_meas_x",   "zmp_meas_y",   "lfoot_x",      "lfoot_y",
    "lfoot_yaw",  "rfoot_x",   "rfoot_y",      "rfoot_yaw",    "support"};
constexpr const char* kTorsoColumns[] = {"torso_x",  "torso_y",  "torso_z", "torso_qw",
                                         "torso_qx", "torso_qy", "torso_qz"};
constexpr const char* kNextColumns[] = {"next_x", "next_y", "next_yaw"};
constexpr const char* kOdometryColumns[] = {"odom_to_world_x", "odom_to_world_y", "odom_to_world_yaw"};

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> fields(1);
  for (char c : line) {
    if (c == ',')
      fields.emplace_back();
    else if (c != '\r')
      fields.back() += c;
  }
  return fields;
}

std::vector<std::string> JointNames(const sim::RobotModel& model) {
  std::vector<std::string> names;
  for (int idx : model.actuated_joints) names.push_back(model.joints[idx].name);
  return names;
}

}  // namespace

SoleKinematics::SoleKinematics(const sim::RobotModel& model) : model_(&model) {
  const sim::SensorConfig names;
  torso_link_ = model.FindLink(names.torso_link);
  if (torso_link_ < 0)
    throw std::invalid_argument(model.source + ": expected a torso link \"" + names.torso_link +
                                "\" for the run log's foot kinematics, got no such link");
  for (size_t side = 0; side < 2; ++side) {
    const std::string& name = names.foot_links[side];
    foot_link_[side] = model.FindLink(name);
    if (foot_link_[side] < 0)
      throw std::invalid_argument(model.source + ": expected a foot link \"" + name +
                                  "\" for the run log's foot kinematics, got no such link");
    const std::vector<sim::CollisionShape>& shapes = model.links[static_cast<size_t>(foot_link_[side])].collisions;
    const auto box = std::find_if(shapes.begin(), shapes.end(),
                                  [](const sim::CollisionShape& c) { return c.kind == sim::ShapeKind::kBox; });
    if (box == shapes.end())
      throw std::invalid_argument(model.source + ": expected a box collision on foot link \"" + name +
                                  "\" (its sole), got none");
    p_FS_[side] = box->T_LS * Eigen::Vector3d(0.0, 0.0, -0.5 * box->size.z());
  }
}

std::array<geometry::Pose2d, 2> SoleKinematics::SolesInWorld(const Eigen::Isometry3d& T_WT,
                                                             const std::vector<double>& q) const {
  const std::vector<Eigen::Isometry3d> T_R = model_->LinkPosesInRoot(q);  // link poses in the root link
  const Eigen::Isometry3d T_WR = T_WT * T_R[static_cast<size_t>(torso_link_)].inverse();
  std::array<geometry::Pose2d, 2> soles;
  for (size_t side = 0; side < 2; ++side) {
    const Eigen::Isometry3d T_WF = T_WR * T_R[static_cast<size_t>(foot_link_[side])];
    const Eigen::Vector3d p_WS = T_WF * p_FS_[side];
    soles[side] = {p_WS.x(), p_WS.y(), std::atan2(T_WF.linear()(1, 0), T_WF.linear()(0, 0))};
  }
  return soles;
}

geometry::Pose2d OdometryToWorld(const std::array<geometry::Pose2d, 2>& soles_W, const geometry::Pose2d& left_O,
                                 const geometry::Pose2d& right_O, const std::array<double, 2>& weight) {
  // The weighted mean of two poses: of the positions, and of the headings as unit vectors.
  auto mean = [&](const geometry::Pose2d& a, const geometry::Pose2d& b) {
    const double sum = weight[0] + weight[1];
    const double wa = weight[0] / sum, wb = weight[1] / sum;
    return geometry::Pose2d{wa * a.x_m + wb * b.x_m, wa * a.y_m + wb * b.y_m,
                            std::atan2(wa * std::sin(a.yaw_rad) + wb * std::sin(b.yaw_rad),
                                       wa * std::cos(a.yaw_rad) + wb * std::cos(b.yaw_rad))};
  };
  const geometry::Pose2d P_W = mean(soles_W[0], soles_W[1]);
  const geometry::Pose2d P_O = mean(left_O, right_O);
  // X_WO = P_W (+) P_O^-1, P_O^-1 being the pose of O's origin seen from P_O.
  return geometry::Compose(P_W, geometry::Relative(P_O, geometry::Pose2d{}));
}

std::array<double, 2> AnchorWeights(const std::array<double, 2>& normal_force_n, int support_foot) {
  std::array<double, 2> weight{0.0, 0.0};
  for (int side = 0; side < 2; ++side) {
    const double force_n = normal_force_n[static_cast<size_t>(side)];
    if ((support_foot == side || support_foot < 0) && force_n >= kMinStandingForceN)
      weight[static_cast<size_t>(side)] = force_n;
  }
  return weight;
}

std::string RunLogHeader(const sim::RobotModel& model) {
  std::string out;
  for (const char* c : kLeadColumns) out += std::string(out.empty() ? "" : ",") + c;
  const std::vector<std::string> joints = JointNames(model);
  for (const auto& n : joints) out += ",q_target_" + n;
  for (const auto& n : joints) out += ",q_" + n;
  for (const char* c : kTorsoColumns) out += std::string(",") + c;
  for (const char* c : kNextColumns) out += std::string(",") + c;
  for (const char* c : kOdometryColumns) out += std::string(",") + c;
  return out + "\n";
}

void AppendRunLogLine(const RunLogRow& r, std::string& out) {
  out += FormatDouble(r.t_s) + "," + r.phase;
  auto add = [&](double v) {
    out += ',';
    out += FormatDouble(v);
  };
  for (const auto* pair : {&r.pelvis_ref_W, &r.pelvis_est_W, &r.com_true_W, &r.zmp_ref_W, &r.zmp_meas_W})
    for (double v : *pair) add(v);
  for (double v : r.left_foot_W) add(v);
  for (double v : r.right_foot_W) add(v);
  add(static_cast<double>(r.support_foot));
  for (double v : r.q_target_rad) add(v);
  for (double v : r.q_rad) add(v);
  for (double v : r.p_WT) add(v);
  for (double v : r.q_WT) add(v);
  for (double v : r.next_foothold_W) add(v);
  for (double v : r.X_WO) add(v);
  out += '\n';
}

RunLogRecorder::RunLogRecorder(const sim::RobotModel& model) : soles_(model) {}

RunLogRow RunLogRecorder::Record(const TickView& v) {
  const sim::GroundTruth& truth = v.truth;
  const loop::ControllerTelemetry& t = v.output.telemetry;
  RunLogRow r;
  r.t_s = v.time_s;
  r.phase = t.phase;
  const Eigen::Quaterniond q(truth.T_WT.linear());
  const Eigen::Vector3d& p = truth.T_WT.translation();
  r.p_WT = {p.x(), p.y(), p.z()};
  r.q_WT = {q.w(), q.x(), q.y(), q.z()};
  r.com_true_W = {truth.p_WCom.x(), truth.p_WCom.y()};
  // The anchor: the feet that stand, weighted by their load; none standing, the last tick's
  // anchor holds; before any, the controller's support foot, or both feet alike.
  const std::array<double, 2> weight =
      AnchorWeights({v.sensors.feet[0].force_F.z(), v.sensors.feet[1].force_F.z()}, t.support_foot);
  if (weight[0] + weight[1] > 0.0 || !have_anchor_) {
    const std::array<double, 2> fallback = t.support_foot == 0   ? std::array<double, 2>{1.0, 0.0}
                                           : t.support_foot == 1 ? std::array<double, 2>{0.0, 1.0}
                                                                 : std::array<double, 2>{1.0, 1.0};
    X_WO_ = OdometryToWorld(soles_.SolesInWorld(truth.T_WT, v.sensors.joint_angle_rad), t.left_foot, t.right_foot,
                            weight[0] + weight[1] > 0.0 ? weight : fallback);
    have_anchor_ = true;
  }
  const geometry::Pose2d& X_WO = X_WO_;
  auto point = [&](double x, double y) {
    const geometry::Pose2d p_W = geometry::Compose(X_WO, {x, y, 0.0});
    return std::array<double, 2>{p_W.x_m, p_W.y_m};
  };
  auto pose = [&](const geometry::Pose2d& p_O) {
    const geometry::Pose2d p_W = geometry::Compose(X_WO, p_O);
    return std::array<double, 3>{p_W.x_m, p_W.y_m, p_W.yaw_rad};
  };
  r.X_WO = {X_WO.x_m, X_WO.y_m, X_WO.yaw_rad};
  r.pelvis_ref_W = point(t.pelvis_ref.x(), t.pelvis_ref.y());
  r.pelvis_est_W = point(t.pelvis_est.x(), t.pelvis_est.y());
  r.zmp_ref_W = point(t.zmp_ref.x(), t.zmp_ref.y());
  r.zmp_meas_W = point(t.zmp_meas.x(), t.zmp_meas.y());
  r.left_foot_W = pose(t.left_foot);
  r.right_foot_W = pose(t.right_foot);
  r.next_foothold_W = pose(t.next_foothold);
  r.support_foot = t.support_foot;
  r.q_target_rad = v.output.q_target;
  r.q_rad = v.sensors.joint_angle_rad;
  return r;
}

std::vector<RunLogRow> ReadRunLog(const std::string& path, const sim::RobotModel& model) {
  std::string reason;
  const std::optional<std::string> text = ReadInputFile(path, reason);
  if (!text)
    throw std::runtime_error(path + ": expected a readable CSV log from \"naowalk walk --log\", got " + reason);
  return ParseRunLog(*text, path, model);
}

std::vector<RunLogRow> ParseRunLog(const std::string& text, const std::string& path, const sim::RobotModel& model) {
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ":1: expected a header line, got an empty file");
  const std::vector<std::string> header = SplitCsv(line);
  std::map<std::string, size_t> column;
  for (size_t i = 0; i < header.size(); ++i) column.emplace(header[i], i);
  auto find = [&](const std::string& name) {
    const auto it = column.find(name);
    if (it == column.end())
      throw std::runtime_error(path + ":1: expected a column \"" + name + "\" in the header, got none (" +
                               std::to_string(header.size()) + " columns; is it a naowalk walk log of " + model.source +
                               "?)");
    return it->second;
  };
  std::vector<size_t> lead, torso, next, odometry, q_target, q;
  for (const char* c : kLeadColumns) lead.push_back(find(c));
  for (const char* c : kTorsoColumns) torso.push_back(find(c));
  const std::vector<std::string> joints = JointNames(model);
  for (const auto& n : joints) q_target.push_back(find("q_target_" + n));
  for (const auto& n : joints) q.push_back(find("q_" + n));
  // A whole log from before the world-frame columns: its feet, pelvis and ZMP were odometry
  // values, which would be drawn in the wrong place.
  if (column.count(kOdometryColumns[0]) == 0)
    throw std::runtime_error(path + ":1: expected a run log with world-frame columns (odom_to_world_x, ...), got " +
                             "one written by an older naowalk (feet, pelvis and ZMP in the odometry frame): " +
                             "re-run the walk with --log");
  for (const char* c : kNextColumns) next.push_back(find(c));
  for (const char* c : kOdometryColumns) odometry.push_back(find(c));

  std::vector<RunLogRow> rows;
  for (int number = 2; std::getline(in, line); ++number) {
    const std::vector<std::string> fields = SplitCsv(line);
    auto where = [&](size_t col) {
      return path + ":" + std::to_string(number) + ": column " + std::to_string(col + 1) + " (" + header[col] + ")";
    };
    if (fields.size() != header.size())
      throw std::runtime_error(path + ":" + std::to_string(number) + ": expected " + std::to_string(header.size()) +
                               " comma-separated values as in the header, got " + std::to_string(fields.size()));
    auto number_at = [&](size_t col) {
      const std::string& s = fields[col];
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(s.c_str(), &end);
      if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v))
        throw std::runtime_error(where(col) + ": expected a finite number, got " + common::QuoteInput(s));
      return v;
    };
    RunLogRow r;
    r.line = number;
    r.t_s = number_at(lead[0]);
    if (!rows.empty() && !(r.t_s > rows.back().t_s))
      throw std::runtime_error(where(lead[0]) + ": expected a time after " + FormatDouble(rows.back().t_s) +
                               " s, got " + fields[lead[0]]);
    r.phase = fields[lead[1]];
    size_t k = 2;
    for (auto* pair : {&r.pelvis_ref_W, &r.pelvis_est_W, &r.com_true_W, &r.zmp_ref_W, &r.zmp_meas_W})
      for (double& v : *pair) v = number_at(lead[k++]);
    for (double& v : r.left_foot_W) v = number_at(lead[k++]);
    for (double& v : r.right_foot_W) v = number_at(lead[k++]);
    const double support = number_at(lead[k]);
    if (support != -1.0 && support != 0.0 && support != 1.0)
      throw std::runtime_error(where(lead[k]) + ": expected -1 (none), 0 (left) or 1 (right), got " + fields[lead[k]]);
    r.support_foot = static_cast<int>(support);
    for (size_t col : q_target) r.q_target_rad.push_back(number_at(col));
    for (size_t col : q) r.q_rad.push_back(number_at(col));
    for (size_t i = 0; i < 3; ++i) r.p_WT[i] = number_at(torso[i]);
    for (size_t i = 0; i < 4; ++i) r.q_WT[i] = number_at(torso[3 + i]);
    const double norm =
        std::sqrt(r.q_WT[0] * r.q_WT[0] + r.q_WT[1] * r.q_WT[1] + r.q_WT[2] * r.q_WT[2] + r.q_WT[3] * r.q_WT[3]);
    if (std::abs(norm - 1.0) > kQuaternionNormTolerance)
      throw std::runtime_error(where(torso[3]) + ": expected a unit torso quaternion (qw..qz), got norm " +
                               FormatDouble(norm));
    for (size_t i = 0; i < 3; ++i) r.next_foothold_W[i] = number_at(next[i]);
    for (size_t i = 0; i < 3; ++i) r.X_WO[i] = number_at(odometry[i]);
    rows.push_back(std::move(r));
  }
  if (rows.empty()) throw std::runtime_error(path + ":2: expected at least one row after the header, got none");
  return rows;
}

Eigen::Isometry3d RunLogTorsoPose(const RunLogRow& r) {
  Eigen::Isometry3d T_WT = Eigen::Isometry3d::Identity();
  T_WT.linear() = Eigen::Quaterniond(r.q_WT[0], r.q_WT[1], r.q_WT[2], r.q_WT[3]).normalized().toRotationMatrix();
  T_WT.translation() = Eigen::Vector3d(r.p_WT[0], r.p_WT[1], r.p_WT[2]);
  return T_WT;
}

sim::SceneOverlay RunLogOverlay(const std::vector<RunLogRow>& rows, size_t i) {
  const RunLogRow& r = rows.at(i);
  sim::SceneOverlay o;
  for (const auto* f : {&r.left_foot_W, &r.right_foot_W, &r.next_foothold_W}) o.planned_footholds.push_back(*f);
  for (size_t k = i + 1 > kRunLogTraceRows ? i + 1 - kRunLogTraceRows : 0; k <= i; ++k) {
    o.com_trace.push_back({rows[k].com_true_W[0], rows[k].com_true_W[1], kTraceLiftM});
    o.zmp_trace.push_back({rows[k].zmp_meas_W[0], rows[k].zmp_meas_W[1], kTraceLiftM});
  }
  o.support_foot = r.support_foot;
  if (r.support_foot >= 0) {
    const auto& f = r.support_foot == 0 ? r.left_foot_W : r.right_foot_W;
    o.support_foot_p_W = {f[0], f[1], kSupportLiftM};
  }
  o.phase = r.phase;
  // Speed: the torso's world-x displacement over the last kRunLogSpeedWindowS, from the
  // earliest row within it (the time column has rounding, hence the slack).
  size_t k = i;
  while (k > 0 && rows[k - 1].t_s >= r.t_s - kRunLogSpeedWindowS - kTimeSlackS) --k;
  o.speed_window_s = kRunLogSpeedWindowS;
  if (k < i) o.speed_x_mps = (r.p_WT[0] - rows[k].p_WT[0]) / (r.t_s - rows[k].t_s);
  return o;
}

void RunLogWindow::Add(RunLogRow row) {
  // Keep between kRunLogTraceRows and twice that: enough for the traces and the speed window.
  if (rows_.size() >= 2 * kRunLogTraceRows) rows_.erase(rows_.begin(), rows_.begin() + kRunLogTraceRows);
  rows_.push_back(std::move(row));
}

sim::SceneOverlay RunLogWindow::Overlay() const { return RunLogOverlay(rows_, rows_.size() - 1); }

}  // namespace naowalk::loop
