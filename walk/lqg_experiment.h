#pragma once
// The paper's two low-level-controller experiments (section "Low Level Controller"), as pure
// deterministic functions of a seed:
//   kKalman:   a walking-like sagittal reference is tracked by the LQR acting on the TRUE
//              state (so estimation does not disturb the plant) while the Kalman filter
//              estimates the state from measurements with two independent Gaussian noises
//              (on x_c and on theta_to): truth, measurement and estimate.
//   kTracking: the full LQG (LQR on the estimate) tracks the reference under the same
//              measurement noise, from an initial error: reference, output and control effort.
// The plant is the discretised two-mass LIPM of walk/lipm.h with process noise; weights and
// process covariances are WalkParams' defaults. Not a tick-path function (returns vectors).

#include <cstdint>
#include <random>
#include <vector>

namespace naowalk::walk {

enum class LqgExperiment { kKalman, kTracking };

struct LqgExperimentResult {
  LqgExperiment kind = LqgExperiment::kKalman;
  std::uint64_t seed = 0;
  double dt_s = 0.02;
  double meas_noise_x_m = 0.0;        // measurement noise std on x_c (m)
  double meas_noise_theta_rad = 0.0;  // measurement noise std on theta_to (rad)
  // Per-tick series (index k at t = k dt).
  std::vector<double> t_s;
  std::vector<double> reference_x_m, truth_x_m, measured_x_m, estimate_x_m;
  std::vector<double> reference_theta_rad, truth_theta_rad, measured_theta_rad, estimate_theta_rad;
  std::vector<double> u_zmp_m, u_thetaddot_radps2;  // applied control input
  // RMS over the whole run.
  double rms_estimate_error_x_m = 0.0;     // estimate vs truth
  double rms_measurement_error_x_m = 0.0;  // measurement vs truth
  double rms_estimate_error_theta_rad = 0.0;
  double rms_measurement_error_theta_rad = 0.0;
  double rms_tracking_error_x_m = 0.0;  // truth vs reference
  double rms_tracking_error_theta_rad = 0.0;
};

// Runs one experiment for duration_s (s) of 0.02 s ticks. Deterministic in seed across
// platforms' standard libraries (std::mt19937_64 plus an explicit Box-Muller transform).
// Throws std::invalid_argument if duration_s is not in (0, 3600].
LqgExperimentResult RunLqgExperiment(LqgExperiment kind, std::uint64_t seed, double duration_s = 10);

// Standard normal draws: std::mt19937_64 and the Box-Muller transform (both values of each
// pair are used), reproducible across standard libraries.
class GaussianSource {
 public:
  explicit GaussianSource(std::uint64_t seed) : rng_(seed) {}
  double Next();

 private:
  double Uniform();  // in (0, 1]
  std::mt19937_64 rng_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace naowalk::walk
