#include "sim/render/render_options.h"

#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace naowalk::render {
namespace {

std::string SizeError(const std::string& got) {
  std::ostringstream out;
  out << "render: size: expected WIDTHxHEIGHT with each in [" << kMinImageSize << ", " << kMaxImageSize << "], got "
      << got;
  return out.str();
}

bool InSizeRange(int value) { return value >= kMinImageSize && value <= kMaxImageSize; }

// Parses all of `text` as a non-negative decimal int.
bool ParseInt(std::string_view text, int* value) {
  if (text.empty()) return false;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, *value);
  return ec == std::errc() && ptr == end && text.front() != '-' && text.front() != '+';
}

std::string FormatPoint(const std::array<double, 3>& p) {
  std::ostringstream out;
  out << "(" << p[0] << ", " << p[1] << ", " << p[2] << ")";
  return out.str();
}

bool IsFinite(const std::array<double, 3>& p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

}  // namespace

CameraMode ParseCameraMode(std::string_view text) {
  if (text == "follow") return CameraMode::kFollow;
  if (text == "side") return CameraMode::kSide;
  if (text == "fixed") return CameraMode::kFixed;
  throw std::invalid_argument("render: camera: expected one of follow, side, fixed, got \"" + std::string(text) + "\"");
}

std::string_view CameraModeName(CameraMode mode) {
  switch (mode) {
    case CameraMode::kFollow: return "follow";
    case CameraMode::kSide: return "side";
    case CameraMode::kFixed: return "fixed";
  }
  return "unknown";
}

std::pair<int, int> ParseImageSize(std::string_view text) {
  const size_t x = text.find('x');
  int width = 0;
  int height = 0;
  if (x == std::string_view::npos || !ParseInt(text.substr(0, x), &width) || !ParseInt(text.substr(x + 1), &height)) {
    throw std::invalid_argument(SizeError("\"" + std::string(text) + "\""));
  }
  if (!InSizeRange(width) || !InSizeRange(height)) {
    throw std::invalid_argument(SizeError(std::string(text)));
  }
  return {width, height};
}

void ValidateRenderOptions(const RenderOptions& options) {
  if (!InSizeRange(options.width) || !InSizeRange(options.height)) {
    throw std::invalid_argument(SizeError(std::to_string(options.width) + "x" + std::to_string(options.height)));
  }
  if (!(options.fov_deg > 1.0 && options.fov_deg < 170.0)) {
    std::ostringstream out;
    out << "render: fov_deg: expected a value in (1, 170) degrees, got " << options.fov_deg;
    throw std::invalid_argument(out.str());
  }
  if (!(options.follow_distance_m > 0.0 && std::isfinite(options.follow_distance_m))) {
    std::ostringstream out;
    out << "render: follow_distance_m: expected a finite value > 0 m, got " << options.follow_distance_m;
    throw std::invalid_argument(out.str());
  }
  if (!(options.follow_height_m >= -10.0 && options.follow_height_m <= 10.0)) {
    std::ostringstream out;
    out << "render: follow_height_m: expected a value in [-10, 10] m, got " << options.follow_height_m;
    throw std::invalid_argument(out.str());
  }
  if (options.camera == CameraMode::kFixed) {
    if (!IsFinite(options.camera_position) || !IsFinite(options.target)) {
      throw std::invalid_argument("render: camera_position, target: expected finite points, got " +
                                  FormatPoint(options.camera_position) + ", " + FormatPoint(options.target));
    }
    const double dx = options.camera_position[0] - options.target[0];
    const double dy = options.camera_position[1] - options.target[1];
    const double dz = options.camera_position[2] - options.target[2];
    if (std::sqrt(dx * dx + dy * dy + dz * dz) < 1e-6) {
      throw std::invalid_argument("render: camera_position: expected a point at least 1e-6 m from target " +
                                  FormatPoint(options.target) + ", got " + FormatPoint(options.camera_position));
    }
  }
}

}  // namespace naowalk::render
