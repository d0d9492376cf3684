// The head camera's noise of a stock rcssserver3d 0.7.3 (RestrictedVisionPerceptor with addNoise
// true, ../shared/reference/nao_simspark.md section 2.6): a calibration offset drawn once per
// perceptor, uniform within +-0.005 m on each camera axis, added to every seen point before the
// view cone decides what is seen; then, for each point seen, the distance gets N(0, 0.0965) x
// distance / 100, the horizontal angle N(0, 0.1480) degrees and the vertical N(0, 0.1225). The
// reference server (addNoise false) has none.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "sim/sensor_model.h"
#include "tools/protocol/perception_text.h"

namespace naowalk::server {

struct VisionNoiseSettings {
  bool enabled = true;
  double calibration_m = 0.005;    // the offset's bound per axis (setNoiseParams' cal_error_abs)
  double distance_sigma = 0.0965;  // percent of the distance
  double horizontal_sigma_deg = 0.1480;
  double vertical_sigma_deg = 0.1225;
};

class VisionNoise {
 public:
  // Draws the calibration offset from `seed` (nothing when disabled).
  VisionNoise(const VisionNoiseSettings& settings, uint64_t seed);
  bool enabled() const { return settings_.enabled; }
  // The fixed offset in the camera frame (+x forward, +y left, +z up), m; zero when disabled.
  const Eigen::Vector3d& calibration() const { return calibration_; }
  // The Gaussian part, on a point already seen (no allocation).
  void Perturb(protocol::Polar* q);

 private:
  VisionNoiseSettings settings_;
  sim::NoiseSource draws_;
  Eigen::Vector3d calibration_ = Eigen::Vector3d::Zero();
};

}  // namespace naowalk::server
