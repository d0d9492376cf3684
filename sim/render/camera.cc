#include "sim/render/camera.h"

#include <cmath>

namespace naowalk::render {
namespace {

using Vec3 = std::array<double, 3>;

constexpr double kPi = 3.14159265358979323846;

// Angle of the follow camera behind the torso, towards its right side: 0 is straight
// behind, 90 deg is the right side. 30 deg shows both legs without hiding one.
constexpr double kFollowSideAngle_rad = 30.0 * kPi / 180.0;

Vec3 Sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double Dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 Cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec3 Normalized(const Vec3& a) {
  const double n = std::sqrt(Dot(a, a));
  return {a[0] / n, a[1] / n, a[2] / n};
}

// Up is +z unless the view is (nearly) vertical, then +x.
Vec3 UpFor(const Vec3& p_WE, const Vec3& p_WT) {
  const Vec3 f = Normalized(Sub(p_WT, p_WE));
  const Vec3 z{0.0, 0.0, 1.0};
  const Vec3 s = Cross(f, z);
  return Dot(s, s) < 1e-12 ? Vec3{1.0, 0.0, 0.0} : z;
}

}  // namespace

CameraPose ComputeCameraPose(const RenderOptions& options, const naowalk::sim::SceneSnapshot& scene) {
  CameraPose pose;
  const Vec3& p_WB = scene.torso_p_W;
  const double d = options.follow_distance_m;
  switch (options.camera) {
    case CameraMode::kFollow: {
      // Behind the torso heading, rotated towards its right side.
      const double yaw = scene.torso_yaw_rad + kPi + kFollowSideAngle_rad;
      pose.p_WE = {p_WB[0] + d * std::cos(yaw), p_WB[1] + d * std::sin(yaw), p_WB[2] + options.follow_height_m};
      pose.p_WT = p_WB;
      break;
    }
    case CameraMode::kSide:
      pose.p_WE = {p_WB[0], p_WB[1] - d, p_WB[2]};
      pose.p_WT = p_WB;
      break;
    case CameraMode::kFixed:
      pose.p_WE = options.camera_position;
      pose.p_WT = options.target;
      break;
  }
  pose.up_W = UpFor(pose.p_WE, pose.p_WT);
  return pose;
}

Matrix4 ViewMatrix(const CameraPose& pose) {
  // Rows s, u, -f rotate world into eye axes; the last column translates the eye to 0.
  const Vec3 f = Normalized(Sub(pose.p_WT, pose.p_WE));
  const Vec3 s = Normalized(Cross(f, pose.up_W));
  const Vec3 u = Cross(s, f);
  const Vec3& e = pose.p_WE;
  return {s[0], u[0], -f[0], 0.0, s[1],       u[1],       -f[1],     0.0,
          s[2], u[2], -f[2], 0.0, -Dot(s, e), -Dot(u, e), Dot(f, e), 1.0};
}

Matrix4 ProjectionMatrix(double fov_deg, int width, int height) {
  const double f = 1.0 / std::tan(0.5 * fov_deg * kPi / 180.0);
  const double aspect = static_cast<double>(width) / height;
  const double n = kNearClip_m;
  const double r = kFarClip_m;
  return {
      f / aspect, 0.0, 0.0, 0.0, 0.0, f, 0.0, 0.0, 0.0, 0.0, (r + n) / (n - r), -1.0, 0.0, 0.0, 2.0 * r * n / (n - r),
      0.0};
}

std::optional<PixelPoint> ProjectToPixel(const CameraPose& pose, double fov_deg, int width, int height,
                                         const std::array<double, 3>& p_W) {
  const Matrix4 v = ViewMatrix(pose);
  const Matrix4 p = ProjectionMatrix(fov_deg, width, height);
  // Eye coordinates, then clip coordinates (column-major products).
  std::array<double, 4> eye{};
  for (int row = 0; row < 4; ++row) {
    eye[row] = v[row] * p_W[0] + v[4 + row] * p_W[1] + v[8 + row] * p_W[2] + v[12 + row];
  }
  if (-eye[2] < kNearClip_m) return std::nullopt;
  std::array<double, 4> clip{};
  for (int row = 0; row < 4; ++row) {
    clip[row] = p[row] * eye[0] + p[4 + row] * eye[1] + p[8 + row] * eye[2] + p[12 + row] * eye[3];
  }
  const double ndc_x = clip[0] / clip[3];
  const double ndc_y = clip[1] / clip[3];
  return PixelPoint{0.5 * (ndc_x + 1.0) * width, 0.5 * (1.0 - ndc_y) * height};
}

}  // namespace naowalk::render
