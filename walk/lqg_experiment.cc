#include "walk/lqg_experiment.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "walk/lqg.h"
#include "walk/planners.h"
#include "walk/walk_params.h"

namespace naowalk::walk {
namespace {

// Measurement noise of the test (the paper does not print its values): 1 cm on the
// lower-body position and 0.03 rad on the torso angle.
constexpr double kMeasNoiseX = 0.01;
constexpr double kMeasNoiseTheta = 0.03;
// Reference: forward walk with 4 cm steps of 0.25 s and a visible torso oscillation.
constexpr double kStepX = 0.04;
constexpr double kStepS = 0.25;
constexpr double kTorsoAmplitude = 0.05;
// Initial truth offset from the reference (x_c m, theta rad) in the tracking run.
constexpr double kInitialErrorX = 0.02;
constexpr double kInitialErrorTheta = 0.05;

double Rms(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0.0;
  for (size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return a.empty() ? 0.0 : std::sqrt(s / static_cast<double>(a.size()));
}

}  // namespace

double GaussianSource::Uniform() {
  // 53 random bits -> (0, 1].
  return (static_cast<double>(rng_() >> 11) + 1.0) * (1.0 / 9007199254740992.0);
}

double GaussianSource::Next() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  const double u1 = Uniform(), u2 = Uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  spare_ = r * std::sin(2.0 * M_PI * u2);
  has_spare_ = true;
  return r * std::cos(2.0 * M_PI * u2);
}

LqgExperimentResult RunLqgExperiment(LqgExperiment kind, std::uint64_t seed, double duration_s) {
  if (!(duration_s > 0.0 && duration_s <= 3600.0)) {
    throw std::invalid_argument(
        "RunLqgExperiment: duration_s: expected a number in (0, 3600] s, "
        "got " +
        std::to_string(duration_s));
  }
  const WalkParams p;
  const LegGeometry geometry = LegGeometry::ForRobotType(p.robot_type);
  const TwoMassModel model = TwoMassFromGeometry(geometry);
  const double z_c = p.z0_torso_m + geometry.p_T_hip.z();
  const LipmContinuous cont = MakeLipm(model, z_c, 0.0);
  const LipmDiscrete d = DiscretizeZoh(cont, kTickS);
  const AugmentedModel aug = AugmentWithIntegrator(d, kTickS);
  Vector6d qd;
  qd << p.lqr_q_x, p.lqr_q_xdot, p.lqr_q_theta, p.lqr_q_thetadot, p.lqr_q_int_x, p.lqr_q_int_theta;
  const LqrGains lqr =
      SolveDiscreteLqr(aug.A, aug.B, qd.asDiagonal(), Eigen::Vector2d(p.lqr_r_zmp, p.lqr_r_thetaddot).asDiagonal());
  const Eigen::Vector4d w_std(p.kf_process_x_m, p.kf_process_xdot_mps, p.kf_process_theta_rad,
                              p.kf_process_thetadot_radps);
  const Eigen::Vector2d v_std(kMeasNoiseX, kMeasNoiseTheta);
  const double omega = std::sqrt(cont.mu);
  const double alpha = model.alpha();
  const double c = alpha * model.l_m / (1.0 + alpha);
  const double offset = alpha / (1.0 + alpha) * model.lean_offset_m;

  // Reference from the planners: ZMP on the support foot (eq:zmpEquation, T_ds = 0), chi by
  // eq:com_traj_x0xf to the midpoint of the feet, torso pitch by the sinusoid.
  const int n = static_cast<int>(std::round(duration_s / kTickS));
  std::vector<Eigen::Vector4d> x_des(n);
  std::vector<Eigen::Vector2d> u_ref(n);
  {
    const int ticks_per_step = static_cast<int>(std::round(kStepS / kTickS));
    double chi0 = 0.0;
    for (int k = 0; k < n; ++k) {
      const int step = k / ticks_per_step;
      const double t = (k % ticks_per_step) * kTickS;
      const double f_i = step * kStepX, f_next = (step + 1) * kStepX;
      const ComPlan1d plan{f_i, chi0, 0.5 * (f_i + f_next), 0.0, kStepS, omega};
      const Sample1d chi = plan.Eval(t);
      if (k % ticks_per_step == ticks_per_step - 1) chi0 = plan.Eval(kStepS).x;
      const SinusoidSample s = GlobalSinusoid(t, kStepS, kStepS, 0.0, 0.0, p.ti_to_rad, kTorsoAmplitude);
      x_des[k] = Eigen::Vector4d(chi.x - c * s.pitch_rad - offset, chi.v - c * s.pitchdot_radps, s.pitch_rad,
                                 s.pitchdot_radps);
      u_ref[k] = Eigen::Vector2d(f_i - offset, s.pitchddot_radps2);
    }
  }

  LqgExperimentResult r;
  r.kind = kind;
  r.seed = seed;
  r.dt_s = kTickS;
  r.meas_noise_x_m = kMeasNoiseX;
  r.meas_noise_theta_rad = kMeasNoiseTheta;
  GaussianSource noise(seed);
  Eigen::Vector4d x = x_des[0];
  if (kind == LqgExperiment::kTracking) {
    x[0] += kInitialErrorX;
    x[2] += kInitialErrorTheta;
  }
  const Eigen::Matrix4d W = w_std.cwiseAbs2().asDiagonal();
  KalmanFilter kf(W, v_std.cwiseAbs2().asDiagonal(), x_des[0],
                  Eigen::Vector4d(kInitialErrorX, 0.05, kInitialErrorTheta, 0.2).cwiseAbs2().asDiagonal());
  Eigen::Vector2d x_i = Eigen::Vector2d::Zero();
  const Matrix24d C = MeasurementC();
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector2d y(x[0] + v_std[0] * noise.Next(), x[2] + v_std[1] * noise.Next());
    kf.Update(y);
    const Eigen::Vector4d& s = kind == LqgExperiment::kKalman ? x : kf.x();
    const Eigen::Vector4d e = s - x_des[k];
    x_i += kTickS * C * e;
    Vector6d z;
    z << e, x_i;
    const Eigen::Vector2d u = u_ref[k] - lqr.K * z;

    r.t_s.push_back(k * kTickS);
    r.reference_x_m.push_back(x_des[k][0]);
    r.truth_x_m.push_back(x[0]);
    r.measured_x_m.push_back(y[0]);
    r.estimate_x_m.push_back(kf.x()[0]);
    r.reference_theta_rad.push_back(x_des[k][2]);
    r.truth_theta_rad.push_back(x[2]);
    r.measured_theta_rad.push_back(y[1]);
    r.estimate_theta_rad.push_back(kf.x()[2]);
    r.u_zmp_m.push_back(u[0]);
    r.u_thetaddot_radps2.push_back(u[1]);

    Eigen::Vector4d w;
    for (int i = 0; i < 4; ++i) w[i] = w_std[i] * noise.Next();
    x = d.A * x + d.B * u + w;
    kf.Predict(d, u);
  }
  r.rms_estimate_error_x_m = Rms(r.estimate_x_m, r.truth_x_m);
  r.rms_measurement_error_x_m = Rms(r.measured_x_m, r.truth_x_m);
  r.rms_estimate_error_theta_rad = Rms(r.estimate_theta_rad, r.truth_theta_rad);
  r.rms_measurement_error_theta_rad = Rms(r.measured_theta_rad, r.truth_theta_rad);
  r.rms_tracking_error_x_m = Rms(r.truth_x_m, r.reference_x_m);
  r.rms_tracking_error_theta_rad = Rms(r.truth_theta_rad, r.reference_theta_rad);
  return r;
}

}  // namespace naowalk::walk
