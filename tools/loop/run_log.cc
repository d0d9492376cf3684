#include "tools/loop/run_log.h"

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

// The columns before the joints and after them, in file order.
constexpr const char* kLeadColumns[] = {
    "t",          "phase",     "pelvis_ref_x", "pelvis_ref_y", "pelvis_est_x", "pelvis_est_y", "com_true_x",
    "com_true_y", "zmp_ref_x", "zmp_ref_y",    "zmp_meas_x",   "zmp_meas_y",   "lfoot_x",      "lfoot_y",
    "lfoot_yaw",  "rfoot_x",   "rfoot_y",      "rfoot_yaw",    "support"};
constexpr const char* kTorsoColumns[] = {"torso_x",  "torso_y",  "torso_z", "torso_qw",
                                         "torso_qx", "torso_qy", "torso_qz"};
constexpr const char* kNextColumns[] = {"next_x", "next_y", "next_yaw"};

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

std::string RunLogHeader(const sim::RobotModel& model) {
  std::string out;
  for (const char* c : kLeadColumns) out += std::string(out.empty() ? "" : ",") + c;
  const std::vector<std::string> joints = JointNames(model);
  for (const auto& n : joints) out += ",q_target_" + n;
  for (const auto& n : joints) out += ",q_" + n;
  for (const char* c : kTorsoColumns) out += std::string(",") + c;
  for (const char* c : kNextColumns) out += std::string(",") + c;
  return out + "\n";
}

void AppendRunLogLine(const RunLogRow& r, std::string& out) {
  out += FormatDouble(r.t_s) + "," + r.phase;
  auto add = [&](double v) {
    out += ',';
    out += FormatDouble(v);
  };
  for (const auto* pair : {&r.pelvis_ref, &r.pelvis_est, &r.com_true_S, &r.zmp_ref, &r.zmp_meas})
    for (double v : *pair) add(v);
  for (double v : r.left_foot) add(v);
  for (double v : r.right_foot) add(v);
  add(static_cast<double>(r.support_foot));
  for (double v : r.q_target_rad) add(v);
  for (double v : r.q_rad) add(v);
  for (double v : r.p_WT) add(v);
  for (double v : r.q_WT) add(v);
  for (double v : r.next_foothold) add(v);
  out += '\n';
}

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
  if (!have_start_) {
    // From the row's own pose, so a reader of the log finds the same frame.
    T_WS_ = RunLogStartFrame(r);
    have_start_ = true;
  }
  const Eigen::Vector3d com_S = T_WS_.inverse() * truth.p_WCom;
  r.pelvis_ref = {t.pelvis_ref.x(), t.pelvis_ref.y()};
  r.pelvis_est = {t.pelvis_est.x(), t.pelvis_est.y()};
  r.com_true_S = {com_S.x(), com_S.y()};
  r.zmp_ref = {t.zmp_ref.x(), t.zmp_ref.y()};
  r.zmp_meas = {t.zmp_meas.x(), t.zmp_meas.y()};
  r.left_foot = {t.left_foot.x_m, t.left_foot.y_m, t.left_foot.yaw_rad};
  r.right_foot = {t.right_foot.x_m, t.right_foot.y_m, t.right_foot.yaw_rad};
  r.next_foothold = {t.next_foothold.x_m, t.next_foothold.y_m, t.next_foothold.yaw_rad};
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
  std::vector<size_t> lead, torso, next, q_target, q;
  for (const char* c : kLeadColumns) lead.push_back(find(c));
  for (const char* c : kTorsoColumns) torso.push_back(find(c));
  const std::vector<std::string> joints = JointNames(model);
  for (const auto& n : joints) q_target.push_back(find("q_target_" + n));
  for (const auto& n : joints) q.push_back(find("q_" + n));
  const bool has_next = column.count(kNextColumns[0]) > 0;
  if (has_next)
    for (const char* c : kNextColumns) next.push_back(find(c));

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
    for (auto* pair : {&r.pelvis_ref, &r.pelvis_est, &r.com_true_S, &r.zmp_ref, &r.zmp_meas})
      for (double& v : *pair) v = number_at(lead[k++]);
    for (double& v : r.left_foot) v = number_at(lead[k++]);
    for (double& v : r.right_foot) v = number_at(lead[k++]);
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
    r.has_next_foothold = has_next;
    if (has_next)
      for (size_t i = 0; i < 3; ++i) r.next_foothold[i] = number_at(next[i]);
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

Eigen::Isometry3d RunLogStartFrame(const RunLogRow& first) {
  const Eigen::Isometry3d T_WT = RunLogTorsoPose(first);
  const double yaw = std::atan2(T_WT.linear()(1, 0), T_WT.linear()(0, 0));
  return Eigen::Translation3d(T_WT.translation().x(), T_WT.translation().y(), 0.0) *
         Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
}

sim::SceneOverlay RunLogOverlay(const std::vector<RunLogRow>& rows, size_t i, const Eigen::Isometry3d& T_WS) {
  const double start_yaw = std::atan2(T_WS.linear()(1, 0), T_WS.linear()(0, 0));
  auto to_field = [&](double x, double y, double z) {
    const Eigen::Vector3d p_W = T_WS * Eigen::Vector3d(x, y, z);
    return std::array<double, 3>{p_W.x(), p_W.y(), p_W.z()};
  };
  const RunLogRow& r = rows.at(i);
  sim::SceneOverlay o;
  std::vector<const std::array<double, 3>*> footholds{&r.left_foot, &r.right_foot};
  if (r.has_next_foothold) footholds.push_back(&r.next_foothold);
  for (const auto* f : footholds) {
    const auto p = to_field((*f)[0], (*f)[1], 0.0);
    o.planned_footholds.push_back({p[0], p[1], (*f)[2] + start_yaw});
  }
  for (size_t k = i + 1 > kRunLogTraceRows ? i + 1 - kRunLogTraceRows : 0; k <= i; ++k) {
    o.com_trace.push_back(to_field(rows[k].com_true_S[0], rows[k].com_true_S[1], 0.002));
    o.zmp_trace.push_back(to_field(rows[k].zmp_meas[0], rows[k].zmp_meas[1], 0.002));
  }
  o.support_foot = r.support_foot;
  if (r.support_foot >= 0) {
    const auto& f = r.support_foot == 0 ? r.left_foot : r.right_foot;
    o.support_foot_p_W = to_field(f[0], f[1], 0.001);
  }
  o.phase = r.phase;
  if (i > 0) o.speed_x_mps = (r.p_WT[0] - rows[i - 1].p_WT[0]) / (r.t_s - rows[i - 1].t_s);
  return o;
}

void RunLogWindow::Add(RunLogRow row) {
  if (rows_.empty()) T_WS_ = RunLogStartFrame(row);
  // Keep between kRunLogTraceRows and twice that: enough for the trace and the speed.
  if (rows_.size() >= 2 * kRunLogTraceRows) rows_.erase(rows_.begin(), rows_.begin() + kRunLogTraceRows);
  rows_.push_back(std::move(row));
}

sim::SceneOverlay RunLogWindow::Overlay() const { return RunLogOverlay(rows_, rows_.size() - 1, T_WS_); }

}  // namespace naowalk::loop
