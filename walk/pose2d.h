// Planar poses: where a frame sits on the ground plane of another, (x, y) in metres and the
// heading yaw in radians, counter-clockwise about z. The walk engine's footholds, the swing
// foot's start and target, and the foot poses a controller reports are Pose2d.
//
// Header-only, C++ standard library only, in its own target (naowalk_geometry) and namespace:
// the walk engine and the controller seam (tools/loop/controller.h, which names nothing of
// walk::) share the type without the seam linking the engine.
#pragma once

#include <cmath>

namespace naowalk::geometry {

struct Pose2d {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;  // counter-clockwise from the parent frame's x axis
};

// An angle (rad) in [-pi, pi], as atan2 gives it.
inline double WrapAngle(double angle_rad) { return std::atan2(std::sin(angle_rad), std::cos(angle_rad)); }

// a (+) b: the pose b, given in the frame of a, in a's parent frame; the yaw wrapped.
inline Pose2d Compose(const Pose2d& a, const Pose2d& b) {
  const double c = std::cos(a.yaw_rad), s = std::sin(a.yaw_rad);
  return {a.x_m + c * b.x_m - s * b.y_m, a.y_m + s * b.x_m + c * b.y_m, WrapAngle(a.yaw_rad + b.yaw_rad)};
}

// a^-1 (+) b: the pose b, given in a's parent frame, in the frame of a; the yaw wrapped.
// Compose(a, Relative(a, b)) is b (up to rounding, and the yaw up to 2 pi).
inline Pose2d Relative(const Pose2d& a, const Pose2d& b) {
  const double c = std::cos(a.yaw_rad), s = std::sin(a.yaw_rad);
  const double dx = b.x_m - a.x_m, dy = b.y_m - a.y_m;
  return {c * dx + s * dy, -s * dx + c * dy, WrapAngle(b.yaw_rad - a.yaw_rad)};
}

}  // namespace naowalk::geometry
