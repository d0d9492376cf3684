// The settle that naowalk agent plays before every walk on a server (agent_run.h): the robot
// hangs kHangM above its beam pose while the servo stage ramps the joints from where they are
// to the initial pose over the first half and holds it over the second. Shared with the
// settle's in-process image (session_start.h), so that both compute the same targets.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/beam.h"
#include "sim/robot_model.h"
#include "tools/loop/controller.h"

namespace naowalk::agent {

inline constexpr double kHangM = 0.05;  // how far above its beam pose the trainer holds the robot while it settles

inline long SettleTicks(double settle_s) { return std::lround(std::max(0.0, settle_s) / loop::kControlPeriodS); }

// The k-th target (k = 0 .. SettleTicks - 1) of a settle from `from` to `stand` in `ticks`.
inline void SettleTarget(const std::vector<double>& from, const std::vector<double>& stand, long k, long ticks,
                         std::vector<double>& target) {
  const long ramp_ticks = std::max(1L, ticks / 2);
  const double a = std::min(1.0, static_cast<double>(k + 1) / static_cast<double>(ramp_ticks));
  for (size_t i = 0; i < target.size(); ++i) target[i] = from[i] + a * (stand[i] - from[i]);
}

// Where naowalk's world beams the torso for `beam` (sim::BeamLinkPoses: the feet 0.5 mm up).
inline Eigen::Vector3d BeamTorsoPosition(const sim::RobotModel& model, const sim::BeamPose& beam) {
  const int torso = model.FindLink("torso");
  return sim::BeamLinkPoses(model, beam)[static_cast<size_t>(torso < 0 ? 0 : torso)].translation();
}

}  // namespace naowalk::agent
