#include "sim/render/render_options.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace naowalk::render {
namespace {

// The message `fn` throws as std::invalid_argument, or "" if it does not throw that.
template <typename Fn>
std::string InvalidArgumentMessage(Fn fn) {
  try {
    fn();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(RenderOptionsTest, ParsesCameraModes) {
  EXPECT_EQ(ParseCameraMode("follow"), CameraMode::kFollow);
  EXPECT_EQ(ParseCameraMode("side"), CameraMode::kSide);
  EXPECT_EQ(ParseCameraMode("fixed"), CameraMode::kFixed);
  for (CameraMode mode : {CameraMode::kFollow, CameraMode::kSide, CameraMode::kFixed}) {
    EXPECT_EQ(ParseCameraMode(CameraModeName(mode)), mode);
  }
}

TEST(RenderOptionsTest, BadCameraModeNamesExpectedAndGot) {
  EXPECT_EQ(InvalidArgumentMessage([] { ParseCameraMode("orbit"); }),
            "render: camera: expected one of follow, side, fixed, got \"orbit\"");
  EXPECT_NE(InvalidArgumentMessage([] { ParseCameraMode("Follow"); }), "");
  EXPECT_NE(InvalidArgumentMessage([] { ParseCameraMode(""); }), "");
}

TEST(RenderOptionsTest, ParsesImageSizes) {
  EXPECT_EQ(ParseImageSize("640x480"), std::make_pair(640, 480));
  EXPECT_EQ(ParseImageSize("321x241"), std::make_pair(321, 241));
  EXPECT_EQ(ParseImageSize("16x4096"), std::make_pair(16, 4096));
}

TEST(RenderOptionsTest, BadImageSizesNameExpectedAndGot) {
  EXPECT_EQ(InvalidArgumentMessage([] { ParseImageSize("10x480"); }),
            "render: size: expected WIDTHxHEIGHT with each in [16, 4096], got 10x480");
  EXPECT_EQ(InvalidArgumentMessage([] { ParseImageSize("abc"); }),
            "render: size: expected WIDTHxHEIGHT with each in [16, 4096], got \"abc\"");
  for (const char* bad : {"640x", "x480", "640X480", "640x480x3", "-640x480", "+640x480", "640 x480", "4097x480",
                          "640x99999999999", ""}) {
    EXPECT_NE(InvalidArgumentMessage([bad] { ParseImageSize(bad); }), "") << bad;
  }
}

TEST(RenderOptionsTest, ValidateNamesTheBadOption) {
  RenderOptions options;
  EXPECT_EQ(InvalidArgumentMessage([&] { ValidateRenderOptions(options); }), "");

  options.width = 10;
  EXPECT_EQ(InvalidArgumentMessage([&] { ValidateRenderOptions(options); }),
            "render: size: expected WIDTHxHEIGHT with each in [16, 4096], got 10x480");

  options = RenderOptions{};
  options.fov_deg = 170.0;
  EXPECT_EQ(InvalidArgumentMessage([&] { ValidateRenderOptions(options); }),
            "render: fov_deg: expected a value in (1, 170) degrees, got 170");
  options.fov_deg = 1.0;
  EXPECT_NE(InvalidArgumentMessage([&] { ValidateRenderOptions(options); }), "");

  options = RenderOptions{};
  options.follow_distance_m = 0.0;
  EXPECT_NE(InvalidArgumentMessage([&] { ValidateRenderOptions(options); }).find("follow_distance_m"),
            std::string::npos);

  options = RenderOptions{};
  options.camera = CameraMode::kFixed;
  options.camera_position = options.target;
  EXPECT_NE(InvalidArgumentMessage([&] { ValidateRenderOptions(options); }).find("camera_position"), std::string::npos);
}

}  // namespace
}  // namespace naowalk::render
