#include "tools/server/field_vision.h"

#include <cmath>

namespace naowalk::server {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;
constexpr double kHalfViewRad = 60.0 * M_PI / 180.0;  // half of the 120 degree view cone, each way

struct Flag {
  const char* name;
  double x, y, z;
};
// In the order the server lists them: the goals' flags, then the corners'.
constexpr Flag kFlags[] = {
    {"G1L", -15.0, 1.05, 0.8}, {"G2L", -15.0, -1.05, 0.8}, {"G2R", 15.0, -1.05, 0.8}, {"G1R", 15.0, 1.05, 0.8},
    {"F1L", -15.0, 10.0, 0.0}, {"F2L", -15.0, -10.0, 0.0}, {"F1R", 15.0, 10.0, 0.0},  {"F2R", 15.0, -10.0, 0.0},
};

struct Segment {
  double x0, y0, x1, y1;
};
constexpr int kCircleChords = 10;
constexpr double kCircleRadiusM = 2.0;
// In the server's order and direction, as recorded facing +x (the halfway line, the right goal
// line, the side lines from the right corners, the right penalty area); the left goal line and
// penalty area, never recorded, are placed and directed by symmetry.
constexpr Segment kStraightLines[] = {
    {0, -10, 0, 10},     {-15, -10, -15, 10},   {15, -10, 15, 10},  {15, 10, -15, 10},
    {15, -10, -15, -10}, {-13.2, 3, -13.2, -3}, {-13.2, 3, -15, 3}, {-13.2, -3, -15, -3},
    {13.2, 3, 13.2, -3}, {13.2, 3, 15, 3},      {13.2, -3, 15, -3},
};

protocol::Polar ToPolar(const Eigen::Vector3d& p_C) {
  protocol::Polar q;
  q.distance_m = p_C.norm();
  q.horizontal_deg = std::atan2(p_C.y(), p_C.x()) * kRadToDeg;
  q.vertical_deg = std::atan2(p_C.z(), std::hypot(p_C.x(), p_C.y())) * kRadToDeg;
  return q;
}

// The view cone as four half-spaces through the camera, n . p >= 0 inside.
const Eigen::Vector3d* ViewPlanes() {
  static const Eigen::Vector3d kPlanes[4] = {
      {std::sin(kHalfViewRad), std::cos(kHalfViewRad), 0.0},   // not beyond 60 degrees right
      {std::sin(kHalfViewRad), -std::cos(kHalfViewRad), 0.0},  // nor left
      {std::sin(kHalfViewRad), 0.0, std::cos(kHalfViewRad)},   // nor down
      {std::sin(kHalfViewRad), 0.0, -std::cos(kHalfViewRad)},  // nor up
  };
  return kPlanes;
}

bool Inside(const Eigen::Vector3d& p_C) {
  const Eigen::Vector3d* planes = ViewPlanes();
  for (int k = 0; k < 4; ++k)
    if (planes[k].dot(p_C) < 0) return false;
  return true;
}

// Clips the segment a-b (camera frame) to the view cone; false if nothing of it is inside.
bool Clip(Eigen::Vector3d& a, Eigen::Vector3d& b) {
  const Eigen::Vector3d* planes = ViewPlanes();
  for (int k = 0; k < 4; ++k) {
    const double da = planes[k].dot(a), db = planes[k].dot(b);
    if (da < 0 && db < 0) return false;
    if (da < 0) a = a + (b - a) * (da / (da - db));
    if (db < 0) b = b + (a - b) * (db / (db - da));
  }
  return (b - a).squaredNorm() > 0;
}

}  // namespace

void SeeField(const Eigen::Isometry3d& T_WC, protocol::SeeText* see, VisionNoise* noise) {
  const Eigen::Isometry3d T_CW = T_WC.inverse();
  const Eigen::Vector3d offset = noise ? noise->calibration() : Eigen::Vector3d::Zero();
  auto seen = [noise](const Eigen::Vector3d& p_C) {
    protocol::Polar q = ToPolar(p_C);
    if (noise) noise->Perturb(&q);
    return q;
  };
  see->object_count = 0;
  for (const Flag& f : kFlags) {
    const Eigen::Vector3d p_C = T_CW * Eigen::Vector3d(f.x, f.y, f.z) + offset;
    if (!Inside(p_C) || see->object_count == protocol::SeeText::kMaxObjects) continue;
    see->objects[static_cast<size_t>(see->object_count++)] = {f.name, seen(p_C)};
  }
  see->line_count = 0;
  auto add = [&](double x0, double y0, double x1, double y1) {
    Eigen::Vector3d a = T_CW * Eigen::Vector3d(x0, y0, 0.0) + offset, b = T_CW * Eigen::Vector3d(x1, y1, 0.0) + offset;
    if (!Clip(a, b) || see->line_count == protocol::SeeText::kMaxLines) return;
    protocol::SeenLine& line = see->lines[static_cast<size_t>(see->line_count++)];
    line.a = seen(a);
    line.b = seen(b);
  };
  for (const Segment& s : kStraightLines) add(s.x0, s.y0, s.x1, s.y1);
  for (int k = 0; k < kCircleChords; ++k) {
    const double a0 = 2 * M_PI * k / kCircleChords, a1 = 2 * M_PI * (k + 1) / kCircleChords;
    add(kCircleRadiusM * std::cos(a0), kCircleRadiusM * std::sin(a0), kCircleRadiusM * std::cos(a1),
        kCircleRadiusM * std::sin(a1));
  }
}

void SeeBall(const Eigen::Isometry3d& T_WC, const Eigen::Vector3d& p_WB, protocol::SeeText* see, VisionNoise* noise) {
  const Eigen::Vector3d p_C = T_WC.inverse() * p_WB + (noise ? noise->calibration() : Eigen::Vector3d::Zero());
  if (!Inside(p_C) || see->object_count == protocol::SeeText::kMaxObjects) return;
  protocol::Polar q = ToPolar(p_C);
  if (noise) noise->Perturb(&q);
  see->objects[static_cast<size_t>(see->object_count++)] = {"B", q};
}

}  // namespace naowalk::server
