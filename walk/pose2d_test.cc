#include "walk/pose2d.h"

#include <gtest/gtest.h>

#include <cmath>

namespace naowalk::geometry {
namespace {

constexpr double kRoundingM = 1e-12;  // a few ulps of the metre-scale poses below

// Oracle: the same poses as homogeneous 3x3 matrices, [R(yaw) p; 0 1].
struct Matrix3 {
  double m[3][3];
};
Matrix3 ToMatrix(const Pose2d& p) {
  const double c = std::cos(p.yaw_rad), s = std::sin(p.yaw_rad);
  return {{{c, -s, p.x_m}, {s, c, p.y_m}, {0, 0, 1}}};
}
Matrix3 Multiply(const Matrix3& a, const Matrix3& b) {
  Matrix3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) r.m[i][j] += a.m[i][k] * b.m[k][j];
  return r;
}
void ExpectPoseMatches(const Pose2d& p, const Matrix3& T) {
  EXPECT_NEAR(p.x_m, T.m[0][2], kRoundingM);
  EXPECT_NEAR(p.y_m, T.m[1][2], kRoundingM);
  EXPECT_NEAR(p.yaw_rad, std::atan2(T.m[1][0], T.m[0][0]), kRoundingM);
}

TEST(GeometryPose2d, ComposeIsTheProductOfHomogeneousTransforms) {
  const Pose2d a{0.3, -0.2, 2.5}, b{-0.1, 0.4, 1.9};  // the yaws sum past pi: wrapped
  const Pose2d ab = Compose(a, b);
  ExpectPoseMatches(ab, Multiply(ToMatrix(a), ToMatrix(b)));
  EXPECT_LE(std::abs(ab.yaw_rad), M_PI);
}

TEST(GeometryPose2d, RelativeUndoesCompose) {
  const Pose2d a{1.2, 0.05, -0.7}, b{1.3, -0.06, 3.0};
  const Pose2d rel = Relative(a, b);
  const Pose2d back = Compose(a, rel);
  EXPECT_NEAR(back.x_m, b.x_m, kRoundingM);
  EXPECT_NEAR(back.y_m, b.y_m, kRoundingM);
  EXPECT_NEAR(back.yaw_rad, b.yaw_rad, kRoundingM);
  // Relative to itself: the identity.
  const Pose2d self = Relative(b, b);
  EXPECT_EQ(self.x_m, 0.0);
  EXPECT_EQ(self.y_m, 0.0);
  EXPECT_EQ(self.yaw_rad, 0.0);
}

TEST(GeometryPose2d, RelativeExpressesAPointInTheFrame) {
  // A frame at (1, 0) facing +y: the point (1, 1) lies 1 m straight ahead of it.
  const Pose2d rel = Relative(Pose2d{1.0, 0.0, M_PI / 2}, Pose2d{1.0, 1.0, M_PI / 2});
  EXPECT_NEAR(rel.x_m, 1.0, kRoundingM);
  EXPECT_NEAR(rel.y_m, 0.0, kRoundingM);
  EXPECT_NEAR(rel.yaw_rad, 0.0, kRoundingM);
}

TEST(GeometryPose2d, WrapAngleKeepsTheDirection) {
  EXPECT_NEAR(WrapAngle(3 * M_PI / 2), -M_PI / 2, kRoundingM);
  EXPECT_NEAR(WrapAngle(-5 * M_PI / 2), -M_PI / 2, kRoundingM);
  EXPECT_NEAR(WrapAngle(0.25), 0.25, kRoundingM);
}

}  // namespace
}  // namespace naowalk::geometry
