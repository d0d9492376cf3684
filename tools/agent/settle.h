// The settle that naowalk agent plays before every walk on a server (agent_run.h): the ball out of
// the way, the robot hanging kHangM above its beam pose while the servo stage ramps the joints
// from where they are to the initial pose over the first half and holds it over the second.
// Shared with the settle's in-process image (session_start.h), so that both compute the same
// targets and places.
#pragma once

#include <Eigen/Core>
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

// Where the ball waits during a walk on a server: the field corner farthest from the walk's
// start, inside the field, so that no walk of naowalk's scenarios (all within 10 m of their
// start) meets it. Field frame, m.
inline Eigen::Vector2d BallPlace(double start_x, double start_y) {
  return Eigen::Vector2d(start_x > 0 ? -14.0 : 14.0, start_y > 0 ? -9.0 : 9.0);
}

// Where naowalk's world beams the torso for `beam` (sim::BeamLinkPoses: the feet 0.5 mm up).
inline Eigen::Vector3d BeamTorsoPosition(const sim::RobotModel& model, const sim::BeamPose& beam) {
  const int torso = model.FindLink("torso");
  return sim::BeamLinkPoses(model, beam)[static_cast<size_t>(torso < 0 ? 0 : torso)].translation();
}

}  // namespace naowalk::agent
