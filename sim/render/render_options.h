// Options of the off-screen renderer and the parsers for their command-line spellings.
#pragma once

#include <array>
#include <string_view>
#include <utility>

namespace naowalk::render {

// Where the camera looks from. All modes look at a point and keep world +z up.
enum class CameraMode {
  kFollow,  // behind and to the right of the torso, turning with the torso yaw
  kSide,    // from the world -y side of the torso, looking along world +y
  kFixed,   // from RenderOptions::camera_position towards RenderOptions::target
};

// Inclusive bounds of each image dimension, pixels.
inline constexpr int kMinImageSize = 16;
inline constexpr int kMaxImageSize = 4096;

struct RenderOptions {
  int width = 640;   // pixels, in [kMinImageSize, kMaxImageSize]
  int height = 480;  // pixels, in [kMinImageSize, kMaxImageSize]
  CameraMode camera = CameraMode::kFollow;
  // kFixed only: eye and look-at point in the world frame W, metres; they must differ.
  std::array<double, 3> camera_position{2.0, -2.0, 1.0};
  std::array<double, 3> target{0.0, 0.0, 0.3};
  // Vertical field of view, degrees, in (1, 170). Wider shows more of the field, smaller
  // robot; 30 to 60 looks natural.
  double fov_deg = 45.0;
  // kFollow and kSide: horizontal distance from the torso to the eye, metres, > 0. 1.5 m
  // frames the 0.57 m Nao with its last steps; raise it to see more footholds.
  double follow_distance_m = 1.5;
  // kFollow only: eye height above the torso point, metres, in [-10, 10]. 0.3 m looks
  // slightly down on the feet; 0 is level.
  double follow_height_m = 0.3;
  bool draw_overlays = true;  // footholds, COM and ZMP traces, support-foot marker
  bool draw_hud = true;       // text line with time, speed and phase (top left)
};

// Parses "follow", "side" or "fixed".
// Throws std::invalid_argument: `render: camera: expected one of follow, side, fixed,
// got "orbit"`.
CameraMode ParseCameraMode(std::string_view text);

// The spelling ParseCameraMode accepts for `mode`.
std::string_view CameraModeName(CameraMode mode);

// Parses "WIDTHxHEIGHT" (e.g. "640x480") into {width, height}, pixels, each in
// [kMinImageSize, kMaxImageSize].
// Throws std::invalid_argument: `render: size: expected WIDTHxHEIGHT with each in
// [16, 4096], got 10x480`.
std::pair<int, int> ParseImageSize(std::string_view text);

// Checks every option against the ranges documented above.
// Throws std::invalid_argument naming the first bad option, the expected range and the value.
void ValidateRenderOptions(const RenderOptions& options);

}  // namespace naowalk::render
