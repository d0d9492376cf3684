// Where rcssserver3d 0.7.3 puts a robot, and how it reads a trainer's move: for naowalk serve,
// and for the in-process image of an agent's session on it (tools/agent/session_start.h),
// which must put the robot exactly where the server does. Std only.
#pragma once

#include <cmath>

namespace naowalk::protocol {

struct Placement {
  double x_m, y_m, yaw_rad;
  double torso_z_m;  // < 0: standing on the ground
};

// The scene's robot: at (0, -1), 1.5 m up, heading 90 degrees, its joints at 0, in free fall.
inline constexpr Placement kScenePlacement{0.0, -1.0, M_PI / 2, 1.5};
// Where (init) puts it (seen on rcssserver3d 0.7.3 for unum 1), facing +x, on the ground.
inline constexpr Placement kInitPlacement{-14.2, 9.2, 0.0, -1.0};

// A move's DEG turns the torso body, whose forward is its own +y: the heading is DEG + 90.
inline double MoveHeadingRad(double rotation_deg) { return (rotation_deg + 90.0) * M_PI / 180.0; }

}  // namespace naowalk::protocol
