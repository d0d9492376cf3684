// naowalk lqg: the paper's two low-level-controller experiments (walk/lqg_experiment.h), with
// their RMS errors as a summary and a CSV that tools/scripts/plot.py lqg draws.
#include <cstdio>
#include <sstream>
#include <string>

#include "tools/cli/commands.h"
#include "tools/common/summary.h"
#include "walk/lqg_experiment.h"

namespace naowalk::cli {
namespace {

// Ratio of two RMS values, 0 when the denominator is 0 (no noise at all).
double Ratio(double num, double den) { return den > 0 ? num / den : 0.0; }

// The columns tools/scripts/plot.py lqg recognises come first (ESTIMATOR_COLUMNS for kalman,
// CONTROLLER_COLUMNS for tracking), in the sagittal COM position x_c (m); the torso angle and
// the other series follow as extra columns.
std::string ToCsv(const walk::LqgExperimentResult& r) {
  std::ostringstream o;
  o.precision(17);
  const bool kalman = r.kind == walk::LqgExperiment::kKalman;
  if (kalman)
    o << "t,truth,measured,estimate,reference,truth_theta,measured_theta,estimate_theta,reference_theta,"
         "u_zmp,u_thetaddot\n";
  else
    o << "t,reference,output,control,estimate,measured,reference_theta,output_theta,estimate_theta,"
         "measured_theta,control_thetaddot\n";
  for (size_t k = 0; k < r.t_s.size(); ++k) {
    if (kalman)
      o << r.t_s[k] << ',' << r.truth_x_m[k] << ',' << r.measured_x_m[k] << ',' << r.estimate_x_m[k] << ','
        << r.reference_x_m[k] << ',' << r.truth_theta_rad[k] << ',' << r.measured_theta_rad[k] << ','
        << r.estimate_theta_rad[k] << ',' << r.reference_theta_rad[k] << ',' << r.u_zmp_m[k] << ','
        << r.u_thetaddot_radps2[k] << '\n';
    else
      o << r.t_s[k] << ',' << r.reference_x_m[k] << ',' << r.truth_x_m[k] << ',' << r.u_zmp_m[k] << ','
        << r.estimate_x_m[k] << ',' << r.measured_x_m[k] << ',' << r.reference_theta_rad[k] << ','
        << r.truth_theta_rad[k] << ',' << r.estimate_theta_rad[k] << ',' << r.measured_theta_rad[k] << ','
        << r.u_thetaddot_radps2[k] << '\n';
  }
  return o.str();
}

}  // namespace

CommandLine LqgCommandLine() {
  CommandLine c("lqg", "--experiment kalman|tracking [options]",
                "Runs one of the paper's low-level controller experiments and prints its RMS errors.");
  c.AddChoice("experiment", "E", "kalman (state estimator) or tracking (controller in noise)", {"kalman", "tracking"})
      .Required("one of kalman, tracking")
      .AddInteger("seed", "N", "seed of the noise (default 1)", 0, 1LL << 62)
      .AddNumber("seconds", "S", "simulated time in s (default 10)", 0.02, 3600.0)
      .AddText("csv", "OUT", "the time series for tools/scripts/plot.py lqg (- for standard output)")
      .AddText("json", "OUT", "the summary as JSON (- for standard output)");
  return c;
}

int RunLqg(const CommandLine& a) {
  const std::string name = a.String("experiment", "");
  const walk::LqgExperiment kind = name == "kalman" ? walk::LqgExperiment::kKalman : walk::LqgExperiment::kTracking;
  const auto seed = static_cast<uint64_t>(a.Integer("seed", 1));
  const double seconds = a.Number("seconds", 10.0);
  CheckOutputOptions(a, {"csv", "json"});
  if (JsonToStdout(a) && a.String("csv", "") == "-")
    a.Fail("csv", "a file when --json is - (standard output holds the JSON alone)", "-");

  const walk::LqgExperimentResult r = walk::RunLqgExperiment(kind, seed, seconds);

  common::Summary s;
  s.Add("experiment", name);
  s.Add("seed", static_cast<long long>(r.seed));
  s.Add("seconds", seconds);
  s.Add("ticks", static_cast<long long>(r.t_s.size()));
  s.Add("meas_noise_x_m", r.meas_noise_x_m);
  s.Add("meas_noise_theta_rad", r.meas_noise_theta_rad);
  s.Add("rms_measurement_error_x_m", r.rms_measurement_error_x_m);
  s.Add("rms_estimate_error_x_m", r.rms_estimate_error_x_m);
  s.Add("rms_measurement_error_theta_rad", r.rms_measurement_error_theta_rad);
  s.Add("rms_estimate_error_theta_rad", r.rms_estimate_error_theta_rad);
  // Below 1: the filter's estimate is closer to the truth than the raw measurement.
  s.Add("estimate_to_measurement_ratio_x", Ratio(r.rms_estimate_error_x_m, r.rms_measurement_error_x_m));
  s.Add("estimate_to_measurement_ratio_theta",
        Ratio(r.rms_estimate_error_theta_rad, r.rms_measurement_error_theta_rad));
  s.Add("rms_tracking_error_x_m", r.rms_tracking_error_x_m);
  s.Add("rms_tracking_error_theta_rad", r.rms_tracking_error_theta_rad);
  // Below 1: the closed loop follows the reference more closely than the sensor noise level.
  s.Add("tracking_to_measurement_ratio_x", Ratio(r.rms_tracking_error_x_m, r.rms_measurement_error_x_m));
  if (auto csv = a.OptionalString("csv")) WriteOutput(*csv, ToCsv(r));
  PrintSummary(a, s);
  return 0;
}

}  // namespace naowalk::cli
