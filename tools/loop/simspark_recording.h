// naowalk's world run against recordings of the real SimSpark server (rcssserver3d 0.7.3;
// tests/data/simspark/): the recorded commands replayed open loop, or the paper's controller
// closing the loop under the recording's protocol, compared perception by perception.
//
// A recording is a CSV with one row per perception and the command sent in reply to it. Joint
// columns come in naowalk's terms (q_<Joint> rad, v_<Joint> rad/s) or in SimSpark's
// (ang_<perceptor> deg, vel_<perceptor> rad/s, SimSpark signs), mapped by
// models/nao_joint_map.csv. The replay starts at the first row after the `beam` row (or at row
// 1 without one): naowalk's robot is beamed as SimSpark beams, torso centre 0.40 m up with the
// recorded joint angles, so both robots drop onto the field from the same pose.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "sim/robot_model.h"
#include "sim/world_config.h"
#include "tools/loop/scenario.h"
#include "walk/walk_params.h"

namespace naowalk::loop {

struct Recording {
  std::string source;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;  // NaN where a cell is empty or not a number
  std::vector<std::string> phase;         // phase_name per row, "" without that column

  int Column(const std::string& name) const;  // -1 if absent
};
// Throws sim::ConfigError naming the file and line for a missing file or a ragged row.
Recording LoadRecording(const std::string& csv_path);

// One row of models/nao_joint_map.csv: naowalk joint, SimSpark effector and perceptor, and the
// sign that maps SimSpark's angle onto naowalk's (q = sign * HJ).
struct JointMapEntry {
  std::string joint, effector, perceptor;
  int sign = 1;
};
std::vector<JointMapEntry> LoadJointMap(const std::string& csv_path);

struct OpenLoopReplay {
  int rows_compared = 0;
  double leg_angle_rms_deg = 0.0;  // the 12 leg joints, every compared row
  double leg_angle_max_error_deg = 0.0;
  // The sum of both feet's normal force: its peak at the landing after the beam, and its RMS
  // error and mean once the robot has settled (`settle_s` after the beam).
  double peak_foot_force_sum_n = 0.0, recorded_peak_foot_force_sum_n = 0.0;
  double foot_force_sum_rms_n = 0.0;
  double foot_force_sum_mean_n = 0.0, recorded_foot_force_sum_mean_n = 0.0;
};
// Sends the recorded velocities, row by row, to a world built with `config` (in the ideal
// timing as the servo's feed-forward, acting a cycle earlier).
OpenLoopReplay ReplayOpenLoop(const Recording& recording, std::shared_ptr<const sim::RobotModel> model,
                              const std::vector<JointMapEntry>& joint_map, const sim::WorldConfig& config,
                              double settle_s = 0.5);

struct WalkReplay {
  bool fell = false, recorded_fell = false;
  double fall_time_s = -1.0, recorded_fall_time_s = -1.0;  // since the walk began
  double distance_x_m = 0.0, recorded_distance_x_m = 0.0;  // walk start to its end or fall
  double early_s = 0.0;                                    // the window of the two below
  double early_leg_angle_rms_deg = 0.0;
  double early_progress_max_error_m = 0.0;  // forward progress, naowalk - SimSpark
};
// The recording's protocol: the recorded commands until the first `walk` row, then the paper's
// controller with `params`, commanded by `scenario` from the walk's start. A fall is SimSpark's
// "not standing" (torso up-vector z below 0.6 or torso below 0.25 m), as the recording flags it.
WalkReplay ReplayWalk(const Recording& recording, std::shared_ptr<const sim::RobotModel> model,
                      const std::vector<JointMapEntry>& joint_map, const walk::WalkParams& params,
                      const Scenario& scenario, const sim::WorldConfig& config, double early_s = 1.5);

}  // namespace naowalk::loop
