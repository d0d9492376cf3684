#include "tools/loop/run_report.h"

namespace naowalk::loop {

common::Summary RunReport(const RunSummary& r, long long seed, const std::string& timing, const std::string& status,
                          double wall, const std::optional<PolicyRecord>& policy) {
  common::Summary s;
  s.Add("scenario", r.scenario);
  s.Add("seed", seed);
  s.Add("timing", timing);
  s.Add("sim_time_s", r.sim_time_s);
  s.Add("fell", r.fell);
  s.Add("fall_time_s", r.fall_time_s);
  s.Add("distance_x_m", r.distance_x_m);
  s.Add("deviation_y_m", r.deviation_y_m);
  s.Add("heading_change_rad", r.heading_change_rad);
  s.Add("mean_speed_x_mps", r.mean_speed_x_mps);
  s.Add("body_forward_m", r.body_forward_m);
  s.Add("body_left_m", r.body_left_m);
  s.Add("progress", r.progress);
  s.Add("off_course_m", r.off_course_m);
  s.Add("progress_rate", r.progress_rate);
  s.Add("steps", r.steps);
  s.Add("status", status);
  s.Add("controller_fault", r.controller_fault);
  for (const auto& [key, value] : PolicyKeys(policy)) s.Add(key, value);
  s.Add("fitness", r.fitness);
  s.Add("wall_time_s", wall);
  s.Add("realtime_factor", wall > 0 ? r.sim_time_s / wall : 0.0);
  s.AddHash("trajectory_hash", r.trajectory_hash);
  return s;
}

}  // namespace naowalk::loop
