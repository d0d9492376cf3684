#include "tools/loop/simspark_recording.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>

#include "sim/input_file.h"
#include "sim/world.h"
#include "tools/loop/paper_controller.h"
#include "tools/loop/servo_stage.h"

namespace naowalk::loop {
namespace {

constexpr double kBeamTorsoHeight_m = 0.40;  // SimSpark's beam puts the torso centre here
constexpr double kDegToRad = M_PI / 180.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

double ParseNumber(const std::string& text) {
  if (text.empty()) return kNaN;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() ? v : kNaN;
}

// Where each actuated joint of the model sits in a recording, and the factors that turn the
// recorded values into naowalk's rad and rad/s.
struct JointColumns {
  std::vector<int> angle, velocity;
  std::vector<double> angle_scale, velocity_scale;
  std::vector<bool> leg;
};

JointColumns FindJointColumns(const Recording& r, const sim::RobotModel& model, const std::vector<JointMapEntry>& map) {
  JointColumns c;
  for (int index : model.actuated_joints) {
    const std::string& name = model.joints[index].name;
    int angle = r.Column("q_" + name), velocity = r.Column("v_" + name);
    double angle_scale = 1.0, velocity_scale = 1.0;
    if (angle < 0) {
      for (const JointMapEntry& e : map) {
        if (e.joint != name) continue;
        angle = r.Column("ang_" + e.perceptor);
        velocity = r.Column("vel_" + e.perceptor);
        angle_scale = e.sign * kDegToRad;
        velocity_scale = e.sign;
      }
    }
    c.angle.push_back(angle);
    c.velocity.push_back(velocity);
    c.angle_scale.push_back(angle_scale);
    c.velocity_scale.push_back(velocity_scale);
    c.leg.push_back(name.find("Hip") != std::string::npos || name.find("Knee") != std::string::npos ||
                    name.find("Ankle") != std::string::npos);
  }
  return c;
}

size_t FirstReplayRow(const Recording& r) {
  for (size_t k = 0; k < r.phase.size(); ++k)
    if (r.phase[k] == "beam") return k + 1;
  return 1;
}

double Cell(const Recording& r, size_t row, int column, double fallback = 0.0) {
  if (column < 0) return fallback;
  const double v = r.rows[row][static_cast<size_t>(column)];
  return std::isfinite(v) ? v : fallback;
}

// The beamed robot of the recording's row `row`: its x, y, heading and joint angles.
sim::BeamPose BeamPoseAt(const Recording& r, size_t row, const JointColumns& joints) {
  sim::BeamPose pose;
  const int x = r.Column("torso_x") >= 0 ? r.Column("torso_x") : r.Column("head_x");
  const int y = r.Column("torso_y") >= 0 ? r.Column("torso_y") : r.Column("head_y");
  pose.x_m = Cell(r, row, x);
  pose.y_m = Cell(r, row, y);
  pose.yaw_rad = Cell(r, row, r.Column("yaw_deg")) * kDegToRad;
  pose.torso_z_m = kBeamTorsoHeight_m;
  for (size_t i = 0; i < joints.angle.size(); ++i)
    pose.joint_angle_rad.push_back(joints.angle_scale[i] * Cell(r, row, joints.angle[i]));
  return pose;
}

void RecordedVelocities(const Recording& r, size_t row, const JointColumns& joints, std::vector<double>& v) {
  v.resize(joints.velocity.size());
  for (size_t i = 0; i < v.size(); ++i) v[i] = joints.velocity_scale[i] * Cell(r, row, joints.velocity[i]);
}

// Squared leg-angle error (rad^2 summed) and the largest one between a world and a row.
void LegAngleError(const Recording& r, size_t row, const JointColumns& joints, const sim::SensorReadings& s,
                   double* sum_sq, int* count, double* max_abs) {
  for (size_t i = 0; i < joints.angle.size(); ++i) {
    if (!joints.leg[i] || joints.angle[i] < 0) continue;
    const double e = s.joint_angle_rad[i] - joints.angle_scale[i] * Cell(r, row, joints.angle[i]);
    *sum_sq += e * e;
    ++*count;
    *max_abs = std::max(*max_abs, std::abs(e));
  }
}

double FootForceSum(const sim::SensorReadings& s) { return s.feet[0].force_F.z() + s.feet[1].force_F.z(); }

bool RecordedFall(const Recording& r, size_t row) {
  return Cell(r, row, r.Column("up_z_est"), 1.0) < 0.6 || Cell(r, row, r.Column("torso_z"), 1.0) < 0.25;
}

}  // namespace

int Recording::Column(const std::string& name) const {
  for (size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return static_cast<int>(i);
  return -1;
}

Recording LoadRecording(const std::string& path) {
  if (const auto why = UnreadableFileReason(path))
    throw sim::ConfigError(path + ": expected a readable recording (CSV), got " + *why);
  std::ifstream in(path);
  Recording r;
  r.source = path;
  std::string line;
  if (!std::getline(in, line)) throw sim::ConfigError(path + ": expected a header line, got an empty file");
  r.columns = SplitCsv(line);
  const int phase = r.Column("phase_name");
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const std::vector<std::string> cells = SplitCsv(line);
    if (cells.size() != r.columns.size())
      throw sim::ConfigError(path + ":" + std::to_string(number) + ": expected " + std::to_string(r.columns.size()) +
                             " cells, got " + std::to_string(cells.size()));
    std::vector<double> row;
    row.reserve(cells.size());
    for (const std::string& cell : cells) row.push_back(ParseNumber(cell));
    r.rows.push_back(std::move(row));
    r.phase.push_back(phase >= 0 ? cells[static_cast<size_t>(phase)] : "");
  }
  if (r.rows.size() < 3)
    throw sim::ConfigError(path + ": expected at least 3 rows, got " + std::to_string(r.rows.size()));
  return r;
}

std::vector<JointMapEntry> LoadJointMap(const std::string& path) {
  if (const auto why = UnreadableFileReason(path))
    throw sim::ConfigError(path + ": expected the joint map (CSV), got " + *why);
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = SplitCsv(line);
  if (header.size() < 4 || header[0] != "joint")
    throw sim::ConfigError(path + ":1: expected the header joint,effector,perceptor,sign,..., got \"" + line + "\"");
  std::vector<JointMapEntry> map;
  for (int number = 2; std::getline(in, line); ++number) {
    const std::vector<std::string> c = SplitCsv(line);
    if (c.size() < 4 || (c[3] != "1" && c[3] != "-1"))
      throw sim::ConfigError(path + ":" + std::to_string(number) +
                             ": expected joint,effector,perceptor,sign with sign 1 or -1");
    map.push_back({c[0], c[1], c[2], c[3] == "1" ? 1 : -1});
  }
  return map;
}

OpenLoopReplay ReplayOpenLoop(const Recording& r, std::shared_ptr<const sim::RobotModel> model,
                              const std::vector<JointMapEntry>& joint_map, const sim::WorldConfig& config,
                              double settle_s) {
  const JointColumns joints = FindJointColumns(r, *model, joint_map);
  const int force_sum = r.Column("frp_sum_fz");
  const size_t start = FirstReplayRow(r);
  sim::World world(model, config);
  world.Beam(BeamPoseAt(r, start, joints));
  OpenLoopReplay out;
  double angle_sq = 0.0, force_sq = 0.0, force_sum_world = 0.0, force_sum_recorded = 0.0;
  int angle_count = 0, settled_rows = 0;
  const long settle_rows = std::lround(settle_s / config.physics.step_s);
  std::vector<double> v;
  for (size_t k = start; k + 1 < r.rows.size(); ++k) {
    RecordedVelocities(r, k, joints, v);
    world.SetJointVelocityCommands(v);
    world.SetJointTargets(world.sensors().joint_angle_rad, v);  // the ideal timing's feed-forward
    world.Step();
    const sim::SensorReadings& s = world.sensors();
    LegAngleError(r, k + 1, joints, s, &angle_sq, &angle_count, &out.leg_angle_max_error_deg);
    ++out.rows_compared;
    const double f_world = FootForceSum(s), f_recorded = Cell(r, k + 1, force_sum);
    if (static_cast<long>(k - start) < settle_rows) {
      out.peak_foot_force_sum_n = std::max(out.peak_foot_force_sum_n, f_world);
      out.recorded_peak_foot_force_sum_n = std::max(out.recorded_peak_foot_force_sum_n, f_recorded);
      continue;
    }
    force_sq += (f_world - f_recorded) * (f_world - f_recorded);
    force_sum_world += f_world;
    force_sum_recorded += f_recorded;
    ++settled_rows;
  }
  const double rows = std::max(1, settled_rows);
  out.leg_angle_rms_deg = std::sqrt(angle_sq / std::max(1, angle_count)) / kDegToRad;
  out.leg_angle_max_error_deg /= kDegToRad;
  out.foot_force_sum_rms_n = std::sqrt(force_sq / rows);
  out.foot_force_sum_mean_n = force_sum_world / rows;
  out.recorded_foot_force_sum_mean_n = force_sum_recorded / rows;
  return out;
}

WalkReplay ReplayWalk(const Recording& r, std::shared_ptr<const sim::RobotModel> model,
                      const std::vector<JointMapEntry>& joint_map, const walk::WalkParams& params,
                      const Scenario& scenario, const sim::WorldConfig& config, double early_s) {
  const JointColumns joints = FindJointColumns(r, *model, joint_map);
  const int t_walk = r.Column("t_walk"), torso_x = r.Column("torso_x");
  if (t_walk < 0 || torso_x < 0)
    throw sim::ConfigError(r.source + ": expected the columns t_walk and torso_x of a walk recording");
  const size_t start = FirstReplayRow(r);
  sim::World world(model, config);
  world.Beam(BeamPoseAt(r, start, joints));
  PaperWalkController controller(*model, params);
  ServoStage servo(*model, controller.servo());
  const Scenario commands = ResolveParamsSteps(scenario, params);
  ControllerOutput out;
  out.q_target = world.sensors().joint_angle_rad;
  out.joint_velocity_radps.assign(out.q_target.size(), 0.0);

  WalkReplay result;
  result.early_s = early_s;
  bool walking = false;
  double x0_world = 0.0, x0_recorded = 0.0, angle_sq = 0.0, angle_max = 0.0;
  int angle_count = 0;
  for (size_t k = start; k + 1 < r.rows.size(); ++k) {
    const bool walk_row = r.phase[k] == "walk";
    if (walk_row && !walking) {
      walking = true;
      controller.Reset();
      servo.Reset();
      x0_world = world.ground_truth().T_WT.translation().x();
      x0_recorded = Cell(r, k, torso_x);
    }
    if (walk_row) {
      controller.Tick(world.sensors(), commands.CommandAt(Cell(r, k, t_walk)), out);
      servo.Compute(world.sensors().joint_angle_rad, out, out.joint_velocity_radps);
    } else {
      RecordedVelocities(r, k, joints, out.joint_velocity_radps);
    }
    world.SetJointVelocityCommands(out.joint_velocity_radps);
    world.Step();
    if (!walking) continue;
    const size_t next = k + 1;
    const double t = Cell(r, next, t_walk);
    const double progress_world = world.ground_truth().T_WT.translation().x() - x0_world;
    const double progress_recorded = Cell(r, next, torso_x) - x0_recorded;
    if (t <= early_s + 1e-9) {
      LegAngleError(r, next, joints, world.sensors(), &angle_sq, &angle_count, &angle_max);
      result.early_progress_max_error_m =
          std::max(result.early_progress_max_error_m, std::abs(progress_world - progress_recorded));
    }
    if (!result.fell) {
      result.distance_x_m = progress_world;
      if (world.fallen()) {
        result.fell = true;
        result.fall_time_s = t;
      }
    }
    if (!result.recorded_fell) {
      result.recorded_distance_x_m = progress_recorded;
      if (RecordedFall(r, next)) {
        result.recorded_fell = true;
        result.recorded_fall_time_s = t;
      }
    }
  }
  result.early_leg_angle_rms_deg = std::sqrt(angle_sq / std::max(1, angle_count)) / kDegToRad;
  return result;
}

}  // namespace naowalk::loop
