#include "sim/render/renderer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim/render/font.h"
#include "sim/render/test_scene.h"

namespace naowalk::render {
namespace {

using naowalk::sim::SceneSnapshot;
using Vec3 = std::array<double, 3>;
using Rgb = std::array<uint8_t, 3>;

// Two independent implementations of the same pinhole model agree to rounding.
constexpr double kProjectionAgreement_px = 1e-9;
// Half-width of the window checked around a projected point: the torso is ~30 px wide in
// these views, so 3 px stays well inside it while allowing for rasterisation rounding.
constexpr int kWindow_px = 3;

Rgb PixelAt(const Image& image, int col, int row) {
  const size_t i = 3 * (static_cast<size_t>(row) * image.width + col);
  return {image.rgb[i], image.rgb[i + 1], image.rgb[i + 2]};
}

// The test's own look-at + perspective projection (gluLookAt / gluPerspective), written
// without the renderer's matrices: returns (x right, y down) in pixels.
std::array<double, 2> ProjectByHand(const Vec3& eye, const Vec3& target, double fov_deg, int width, int height,
                                    const Vec3& p) {
  auto sub = [](const Vec3& a, const Vec3& b) { return Vec3{a[0] - b[0], a[1] - b[1], a[2] - b[2]}; };
  auto dot = [](const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  auto unit = [&](const Vec3& a) {
    const double n = std::sqrt(dot(a, a));
    return Vec3{a[0] / n, a[1] / n, a[2] / n};
  };
  const Vec3 forward = unit(sub(target, eye));
  const Vec3 right = unit({forward[1], -forward[0], 0.0});  // forward x +z
  const Vec3 up = {right[1] * forward[2] - right[2] * forward[1], right[2] * forward[0] - right[0] * forward[2],
                   right[0] * forward[1] - right[1] * forward[0]};
  const Vec3 d = sub(p, eye);
  const double depth = dot(d, forward);
  const double focal_px = 0.5 * height / std::tan(0.5 * fov_deg * M_PI / 180.0);
  return {0.5 * width + focal_px * dot(d, right) / depth, 0.5 * height - focal_px * dot(d, up) / depth};
}

RenderOptions FixedCamera(int width, int height) {
  RenderOptions options;
  options.width = width;
  options.height = height;
  options.camera = CameraMode::kFixed;
  options.camera_position = {1.2, -1.2, 0.45};
  options.target = {0.0, 0.0, 0.35};
  options.fov_deg = 40.0;
  options.draw_hud = false;
  return options;
}

TEST(RendererTest, ProjectToPixelMatchesHandWrittenPinhole) {
  const RenderOptions options = FixedCamera(320, 240);
  const SceneSnapshot scene = testing::StandingNao();
  const CameraPose pose = ComputeCameraPose(options, scene);
  for (const Vec3& p : {Vec3{0.0, 0.0, 0.385}, Vec3{0.0, 0.0, 0.54}, Vec3{0.3, 0.2, 0.0}, Vec3{-1.0, 2.0, 1.5}}) {
    const auto pixel = ProjectToPixel(pose, options.fov_deg, options.width, options.height, p);
    ASSERT_TRUE(pixel.has_value());
    const auto expected =
        ProjectByHand(options.camera_position, options.target, options.fov_deg, options.width, options.height, p);
    EXPECT_NEAR(pixel->x, expected[0], kProjectionAgreement_px);
    EXPECT_NEAR(pixel->y, expected[1], kProjectionAgreement_px);
  }
  // The look-at target lands at the image centre; a point behind the eye is not projected.
  const auto centre = ProjectToPixel(pose, options.fov_deg, 320, 240, options.target);
  EXPECT_NEAR(centre->x, 160.0, kProjectionAgreement_px);
  EXPECT_NEAR(centre->y, 120.0, kProjectionAgreement_px);
  EXPECT_FALSE(ProjectToPixel(pose, options.fov_deg, 320, 240, {2.4, -2.4, 0.55}).has_value());
}

TEST(RendererTest, TorsoIsDrawnWhereItProjectsAndTheSkyAboveTheHeadIsEmpty) {
  const RenderOptions options = FixedCamera(321, 241);  // odd sizes on purpose
  const SceneSnapshot scene = testing::StandingNao();
  Renderer renderer(options);
  const Image image = renderer.Render(scene);
  ASSERT_EQ(image.width, 321);
  ASSERT_EQ(image.height, 241);
  ASSERT_EQ(image.rgb.size(), 321u * 241u * 3u);

  const auto torso = ProjectByHand(options.camera_position, options.target, options.fov_deg, options.width,
                                   options.height, scene.torso_p_W);
  const int tc = static_cast<int>(torso[0]);
  const int tr = static_cast<int>(torso[1]);
  for (int row = tr - kWindow_px; row <= tr + kWindow_px; ++row) {
    for (int col = tc - kWindow_px; col <= tc + kWindow_px; ++col) {
      const Rgb p = PixelAt(image, col, row);
      EXPECT_NE(p, kSkyRgb) << "col " << col << " row " << row;
      // Lit torso blue: blue dominates whatever the shading.
      EXPECT_GT(p[2], p[0] + 40) << "col " << col << " row " << row;
      EXPECT_GT(p[2], p[1] + 20) << "col " << col << " row " << row;
    }
  }

  // Sky: everything above a point 0.15 m over the head, in a band around the head column.
  // Rays through it rise from the 0.45 m eye, so they meet neither the ground nor the robot.
  const auto above = ProjectByHand(options.camera_position, options.target, options.fov_deg, options.width,
                                   options.height, {0.0, 0.0, 0.54 + 0.065 + 0.15});
  ASSERT_GT(above[1], 5.0);
  int sky_pixels = 0;
  for (int row = 0; row <= static_cast<int>(above[1]); ++row) {
    for (int col = static_cast<int>(above[0]) - 20; col <= static_cast<int>(above[0]) + 20; ++col) {
      EXPECT_EQ(PixelAt(image, col, row), kSkyRgb) << "col " << col << " row " << row;
      ++sky_pixels;
    }
  }
  EXPECT_GT(sky_pixels, 200);
}

TEST(RendererTest, SameSnapshotGivesIdenticalBytesFromAnyRenderer) {
  RenderOptions options;  // follow camera, overlays and HUD on
  const SceneSnapshot scene = testing::StandingNao();
  SceneSnapshot other = scene;
  other.time_s = 7.5;
  other.torso_yaw_rad = 0.7;
  other.shapes[0].p_WS[0] += 0.05;

  Renderer first(options);
  const Image a = first.Render(scene);
  const Image b = first.Render(scene);
  EXPECT_EQ(a.rgb, b.rgb);
  // Rendering something else in between carries no state over.
  const Image c = first.Render(other);
  EXPECT_NE(a.rgb, c.rgb);
  EXPECT_EQ(first.Render(scene).rgb, a.rgb);

  Renderer second(options);
  EXPECT_EQ(second.Render(scene).rgb, a.rgb);
  // Interleaving two contexts on one thread still gives the same bytes.
  EXPECT_EQ(first.Render(other).rgb, c.rgb);
  EXPECT_EQ(second.Render(other).rgb, c.rgb);
}

TEST(RendererTest, HudShowsTheGlyphsOfItsText) {
  RenderOptions options;
  const SceneSnapshot scene = testing::StandingNao();
  const std::string text = HudText(scene);
  ASSERT_EQ(text, "T 1.24 S  VX(1S) 0.12 M/S  PHASE ds");
  for (char c : text) EXPECT_TRUE(HasGlyph(c)) << "'" << c << "' would be drawn as '?'";
  // The label names the speed's window, and none when its producer gives none.
  SceneSnapshot half = scene;
  half.overlay.speed_window_s = 0.5;
  EXPECT_EQ(HudText(half), "T 1.24 S  VX(0.5S) 0.12 M/S  PHASE ds");
  half.overlay.speed_window_s = 0.0;
  EXPECT_EQ(HudText(half), "T 1.24 S  VX 0.12 M/S  PHASE ds");
  const Image image = Renderer(options).Render(scene);
  const int cell = HudCellPx(options.height);
  const Rgb white{255, 255, 255};
  int lit = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    const Glyph& glyph = GlyphFor(text[i]);
    for (int row = 0; row < kGlyphHeight; ++row) {
      for (int col = 0; col < kGlyphWidth; ++col) {
        const bool on = (glyph[row] >> (kGlyphWidth - 1 - col)) & 1;
        for (int k = 0; k < cell * cell; ++k) {
          const int x = kHudOriginPx + (static_cast<int>(i) * kGlyphAdvance + col) * cell + k % cell;
          const int y = kHudOriginPx + row * cell + k / cell;
          if (on) {
            EXPECT_EQ(PixelAt(image, x, y), white) << "char " << i << " x " << x << " y " << y;
            ++lit;
          } else {
            EXPECT_NE(PixelAt(image, x, y), white) << "char " << i << " x " << x << " y " << y;
          }
        }
      }
    }
  }
  EXPECT_GT(lit, 100);

  // Without the HUD the text area shows the scene instead.
  options.draw_hud = false;
  const Image plain = Renderer(options).Render(scene);
  EXPECT_NE(PixelAt(plain, kHudOriginPx, kHudOriginPx), white);  // top-left cell of 'T'
}

TEST(RendererTest, FontHasEveryHudCharacterAndDistinctGlyphs) {
  const std::string chars = " 0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZ.,:-+=/%()_?";
  for (size_t i = 0; i < chars.size(); ++i) {
    EXPECT_TRUE(HasGlyph(chars[i])) << chars[i];
    for (size_t j = i + 1; j < chars.size(); ++j) {
      EXPECT_NE(GlyphFor(chars[i]), GlyphFor(chars[j])) << chars[i] << " vs " << chars[j];
    }
  }
  EXPECT_EQ(GlyphFor('s'), GlyphFor('S'));
  EXPECT_FALSE(HasGlyph('#'));
  EXPECT_EQ(GlyphFor('#'), GlyphFor('?'));
}

TEST(RendererTest, FootholdOverlayAndShadowAppearWhereTheyProject) {
  // Camera above and in front, looking down at the ground ahead of the robot.
  RenderOptions options = FixedCamera(320, 240);
  options.camera_position = {1.4, 0.0, 1.2};
  options.target = {0.3, 0.0, 0.0};
  SceneSnapshot scene = testing::StandingNao();
  scene.overlay.planned_footholds = {{0.6, 0.3, 0.0}};  // clear of the robot and its shadow
  scene.overlay.com_trace.clear();
  scene.overlay.zmp_trace.clear();
  const CameraPose pose = ComputeCameraPose(options, scene);

  const auto foothold = ProjectToPixel(pose, options.fov_deg, 320, 240, {0.6, 0.3, 0.0});
  ASSERT_TRUE(foothold.has_value());
  const Image with = Renderer(options).Render(scene);
  RenderOptions no_overlays = options;
  no_overlays.draw_overlays = false;
  const Image without = Renderer(no_overlays).Render(scene);
  const Rgb on = PixelAt(with, static_cast<int>(foothold->x), static_cast<int>(foothold->y));
  const Rgb off = PixelAt(without, static_cast<int>(foothold->x), static_cast<int>(foothold->y));
  EXPECT_GT(off[1], off[0] + 40);  // field green
  EXPECT_GT(off[1], off[2] + 40);
  EXPECT_GT(on[2], off[2] + 15);  // the translucent cyan fill raises blue

  // The shadow of a ball floating clear of the robot: its centre projected along the sun
  // onto z = 0 is darker than the same ground point without the ball.
  SceneSnapshot with_ball = scene;
  const Vec3 ball{0.7, -0.3, 0.4};
  with_ball.shapes.push_back(
      testing::Shape(naowalk::sim::ShapeKind::kSphere, {0.05, 0, 0}, ball, naowalk::sim::BodyPart::kOther, "ball"));
  const Vec3 shadow{ball[0] - ball[2] * kSunDirection_W[0] / kSunDirection_W[2],
                    ball[1] - ball[2] * kSunDirection_W[1] / kSunDirection_W[2], 0.0};
  const auto shadow_px = ProjectToPixel(pose, options.fov_deg, 320, 240, shadow);
  ASSERT_TRUE(shadow_px.has_value());
  const Image shaded = Renderer(no_overlays).Render(with_ball);
  const Rgb dark = PixelAt(shaded, static_cast<int>(shadow_px->x), static_cast<int>(shadow_px->y));
  const Rgb bright = PixelAt(without, static_cast<int>(shadow_px->x), static_cast<int>(shadow_px->y));
  for (int ch = 0; ch < 3; ++ch) EXPECT_LT(dark[ch] + 20, bright[ch]) << "channel " << ch;
}

TEST(RendererTest, FollowAndSideCamerasAimAtTheTorso) {
  SceneSnapshot scene = testing::StandingNao();
  for (naowalk::sim::SceneShape& shape : scene.shapes) {
    shape.p_WS[0] += 1.0;
    shape.p_WS[1] += 2.0;
  }
  scene.torso_p_W = {1.0, 2.0, 0.385};
  scene.torso_yaw_rad = M_PI / 2;  // facing +y: behind is -y, the right side is +x
  RenderOptions options;
  const CameraPose follow = ComputeCameraPose(options, scene);
  EXPECT_EQ(follow.p_WT, scene.torso_p_W);
  EXPECT_LT(follow.p_WE[1], scene.torso_p_W[1] - 0.5 * options.follow_distance_m);
  EXPECT_GT(follow.p_WE[0], scene.torso_p_W[0]);
  EXPECT_NEAR(std::hypot(follow.p_WE[0] - 1.0, follow.p_WE[1] - 2.0), options.follow_distance_m, 1e-12);
  EXPECT_NEAR(follow.p_WE[2], 0.385 + options.follow_height_m, 1e-12);

  options.camera = CameraMode::kSide;
  const CameraPose side = ComputeCameraPose(options, scene);
  EXPECT_EQ(side.p_WE, (Vec3{1.0, 2.0 - options.follow_distance_m, 0.385}));
  EXPECT_EQ(side.p_WT, scene.torso_p_W);

  // In both, the torso (the look-at point) is drawn at the image centre. The arms are
  // taken off: from the side the right arm hides the torso centre.
  SceneSnapshot armless = scene;
  armless.shapes.erase(
      std::remove_if(armless.shapes.begin(), armless.shapes.end(),
                     [](const naowalk::sim::SceneShape& shape) { return shape.part == naowalk::sim::BodyPart::kArm; }),
      armless.shapes.end());
  ASSERT_LT(armless.shapes.size(), scene.shapes.size());
  for (CameraMode mode : {CameraMode::kFollow, CameraMode::kSide}) {
    options.camera = mode;
    options.draw_overlays = false;
    const Image image = Renderer(options).Render(armless);
    const Rgb p = PixelAt(image, options.width / 2, options.height / 2);
    EXPECT_GT(p[2], p[0] + 40) << CameraModeName(mode);
  }

  // Looking straight down still gives a valid camera.
  options.camera = CameraMode::kFixed;
  options.camera_position = {0.0, 0.0, 3.0};
  options.target = {0.0, 0.0, 0.0};
  EXPECT_EQ(ComputeCameraPose(options, scene).up_W, (Vec3{1.0, 0.0, 0.0}));
  const Image top = Renderer(options).Render(testing::StandingNao());
  const Rgb head = PixelAt(top, options.width / 2, options.height / 2);
  EXPECT_GT(head[0], 150);  // the white head seen from above
}

TEST(RendererTest, BadOptionsThrowInTheConstructor) {
  RenderOptions options;
  options.width = 10;
  try {
    Renderer renderer(options);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "render: size: expected WIDTHxHEIGHT with each in [16, 4096], got 10x480");
  }
  options = RenderOptions{};
  options.fov_deg = 0.5;
  EXPECT_THROW(Renderer{options}, std::invalid_argument);
}

}  // namespace
}  // namespace naowalk::render
