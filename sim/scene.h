// A plain snapshot of what a world looks like at one instant, for renderers and logs.
// It holds no ODE or urdfdom types: the renderer (sim/render) depends on this header only.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace naowalk::sim {

enum class ShapeKind { kBox, kSphere, kCapsule, kCylinder };

// The part of the robot a shape belongs to, so renderers can colour parts apart.
enum class BodyPart { kTorso, kHead, kArm, kLeg, kFoot, kOther };

// One visible primitive, placed in the world frame W (x forward, y left, z up; metres).
struct SceneShape {
  ShapeKind kind = ShapeKind::kBox;
  // Box: full edge lengths along the shape's local x, y, z.
  // Sphere: size[0] = radius. Capsule and cylinder: size[0] = radius, size[1] = length of
  // the cylindrical part along the local z axis (a capsule adds a hemisphere at each end).
  std::array<double, 3> size{0.0, 0.0, 0.0};
  std::array<double, 3> p_WS{0.0, 0.0, 0.0};       // shape centre
  std::array<double, 4> q_WS{1.0, 0.0, 0.0, 0.0};  // orientation quaternion (w, x, y, z)
  BodyPart part = BodyPart::kOther;
  std::string link_name;  // URDF link the shape belongs to
};

// Optional walk overlays, all in the world frame.
struct SceneOverlay {
  std::vector<std::array<double, 3>> planned_footholds;  // (x, y, yaw)
  std::vector<std::array<double, 3>> com_trace;          // recent COM positions
  std::vector<std::array<double, 3>> zmp_trace;          // recent ZMP positions (z = 0)
  int support_foot = -1;                                 // -1 none, 0 left, 1 right
  std::array<double, 3> support_foot_p_W{0.0, 0.0, 0.0};
  std::string
      phase;  // the walk phase as walk::ToString names it: "Idle", "Initialize", "SingleSupport", "DoubleSupport"
  // Forward (world-x) speed (m/s): the torso's mean velocity over the last speed_window_s
  // seconds, or as its producer says when speed_window_s is 0.
  double speed_x_mps = 0.0;
  double speed_window_s = 0.0;
};

struct SceneSnapshot {
  double time_s = 0.0;
  std::vector<SceneShape> shapes;
  std::array<double, 3> torso_p_W{0.0, 0.0, 0.0};  // camera targets follow this point
  double torso_yaw_rad = 0.0;
  SceneOverlay overlay;
};

}  // namespace naowalk::sim
