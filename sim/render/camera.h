// Camera placement and the pinhole projection shared by the renderer and its tests.
// Pure math: no OpenGL. The renderer loads exactly these matrices, so ProjectToPixel
// predicts where a world point lands in a rendered Image.
#pragma once

#include <array>
#include <optional>

#include "sim/render/render_options.h"
#include "sim/scene.h"

namespace naowalk::render {

// A look-at camera in the world frame W, metres.
struct CameraPose {
  std::array<double, 3> p_WE{0.0, 0.0, 0.0};  // eye
  std::array<double, 3> p_WT{0.0, 0.0, 0.0};  // look-at target, differs from the eye
  std::array<double, 3> up_W{0.0, 0.0, 1.0};  // not parallel to p_WT - p_WE
};

// Clip planes of the perspective projection, metres from the eye along the view axis.
inline constexpr double kNearClip_m = 0.05;
inline constexpr double kFarClip_m = 200.0;

// The camera for `options.camera` looking at `scene.torso_p_W` (kFollow, kSide) or at
// `options.target` (kFixed). Stateless: the pose depends on this snapshot only.
// Up is world +z, or world +x when the view is vertical.
CameraPose ComputeCameraPose(const RenderOptions& options, const naowalk::sim::SceneSnapshot& scene);

// Column-major 4x4 matrices, as glLoadMatrixd takes them.
using Matrix4 = std::array<double, 16>;

// World-to-eye transform (gluLookAt convention: the eye looks down its -z axis).
Matrix4 ViewMatrix(const CameraPose& pose);

// Perspective projection (gluPerspective convention) with vertical field of view
// `fov_deg` degrees and aspect width / height, clip planes kNearClip_m and kFarClip_m.
Matrix4 ProjectionMatrix(double fov_deg, int width, int height);

// Image coordinates in pixels: x to the right from the left edge, y down from the top
// edge, so pixel (col, row) of an Image covers [col, col + 1) x [row, row + 1).
struct PixelPoint {
  double x = 0.0;
  double y = 0.0;
};

// Where the world point p_W lands in a width x height image seen from `pose`;
// std::nullopt when the point is not in front of the near clip plane.
std::optional<PixelPoint> ProjectToPixel(const CameraPose& pose, double fov_deg, int width, int height,
                                         const std::array<double, 3>& p_W);

}  // namespace naowalk::render
