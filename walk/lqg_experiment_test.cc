#include "walk/lqg_experiment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace naowalk::walk {
namespace {

// The estimate must be well below the raw measurement's error (the paper's figure shows the
// estimate hugging the truth); 0.5 leaves margin across seeds.
constexpr double kMaxKalmanRatio = 0.5;

TEST(WalkLqgExperiment, KalmanEstimateBeatsMeasurement) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const LqgExperimentResult r = RunLqgExperiment(LqgExperiment::kKalman, seed);
    const double ratio_x = r.rms_estimate_error_x_m / r.rms_measurement_error_x_m;
    const double ratio_theta = r.rms_estimate_error_theta_rad / r.rms_measurement_error_theta_rad;
    std::printf(
        "seed %llu: RMS x estimate %.4f m / measurement %.4f m = %.3f; theta %.4f / "
        "%.4f rad = %.3f\n",
        static_cast<unsigned long long>(seed), r.rms_estimate_error_x_m, r.rms_measurement_error_x_m, ratio_x,
        r.rms_estimate_error_theta_rad, r.rms_measurement_error_theta_rad, ratio_theta);
    EXPECT_LT(ratio_x, kMaxKalmanRatio);
    EXPECT_LT(ratio_theta, kMaxKalmanRatio);
    // The measurement noise really has the configured size.
    EXPECT_NEAR(r.rms_measurement_error_x_m, r.meas_noise_x_m, 0.15 * r.meas_noise_x_m);
    ASSERT_EQ(r.t_s.size(), 500u);
  }
}

TEST(WalkLqgExperiment, TrackingFollowsReferenceUnderNoise) {
  const LqgExperimentResult r = RunLqgExperiment(LqgExperiment::kTracking, 7);
  std::printf("tracking RMS x %.4f m, theta %.4f rad\n", r.rms_tracking_error_x_m, r.rms_tracking_error_theta_rad);
  // Tracking error (including the initial 2 cm offset) stays below the sensor noise.
  EXPECT_LT(r.rms_tracking_error_x_m, r.meas_noise_x_m);
  // After the first second the error never exceeds 3 sensor sigmas, and its RMS is below one,
  // while the reference travels forward over a metre.
  double sum2 = 0.0;
  for (size_t k = 50; k < r.t_s.size(); ++k) {
    const double e = r.truth_x_m[k] - r.reference_x_m[k];
    EXPECT_LT(std::abs(e), 3.0 * r.meas_noise_x_m) << k;
    sum2 += e * e;
  }
  EXPECT_LT(std::sqrt(sum2 / static_cast<double>(r.t_s.size() - 50)), r.meas_noise_x_m);
  EXPECT_GT(r.reference_x_m.back(), 1.0);
}

TEST(WalkLqgExperiment, DeterministicPerSeed) {
  const LqgExperimentResult a = RunLqgExperiment(LqgExperiment::kTracking, 42, 3.0);
  const LqgExperimentResult b = RunLqgExperiment(LqgExperiment::kTracking, 42, 3.0);
  const LqgExperimentResult c = RunLqgExperiment(LqgExperiment::kTracking, 43, 3.0);
  EXPECT_EQ(a.measured_x_m, b.measured_x_m);
  EXPECT_EQ(a.truth_x_m, b.truth_x_m);
  EXPECT_NE(a.measured_x_m, c.measured_x_m);
  EXPECT_THROW(RunLqgExperiment(LqgExperiment::kKalman, 1, -1.0), std::invalid_argument);
}

TEST(WalkGaussianSource, StandardNormalMoments) {
  GaussianSource g(5);
  double sum = 0, sum2 = 0;
  constexpr int kN = 200000;
  for (int i = 0; i < kN; ++i) {
    const double v = g.Next();
    sum += v;
    sum2 += v * v;
  }
  // Standard errors: mean 1/sqrt(N) = 0.0022, variance sqrt(2/N) = 0.0032; 5 sigma.
  EXPECT_NEAR(sum / kN, 0.0, 0.011);
  EXPECT_NEAR(sum2 / kN, 1.0, 0.016);
}

}  // namespace
}  // namespace naowalk::walk
