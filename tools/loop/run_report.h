// The report of one closed-loop run, as every front end gives it: `naowalk walk` and `naowalk
// agent` print it ("key: value" lines, --json), Python's run_scenario() returns it as a dict
// (json.loads of the same JSON). One list of keys, so the three cannot drift apart.
#pragma once

#include <optional>
#include <string>

#include "tools/common/summary.h"
#include "tools/loop/closed_loop.h"
#include "tools/loop/policy_record.h"

namespace naowalk::loop {

// The run's keys in their order: scenario, seed, timing, sim_time_s, fell, fall_time_s,
// distance_x_m, deviation_y_m, heading_change_rad, mean_speed_x_mps, body_forward_m,
// body_left_m, progress, off_course_m, progress_rate, steps, status, controller_fault, policy
// (and policy_digest with a policy: PolicyKeys), fitness, wall_time_s, realtime_factor,
// trajectory_hash (16 hex digits). `timing` and `status` are the caller's words for the world
// ("simspark", "server") and how the run ended ("ok", "fallen"); `policy` is the record of the
// run's learned residual, nullopt for none. The agent appends its own keys after these.
common::Summary RunReport(const RunSummary& run, long long seed, const std::string& timing, const std::string& status,
                          double wall_time_s, const std::optional<PolicyRecord>& policy);

}  // namespace naowalk::loop
