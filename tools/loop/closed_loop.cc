#include "tools/loop/closed_loop.h"

#include <cmath>
#include <stdexcept>

#include "sim/splitmix64.h"

namespace naowalk::loop {
namespace {

double Uniform(uint64_t& state, double half_width) {
  const double u = static_cast<double>(sim::NextSplitMix64(state) >> 11) * 0x1.0p-53;  // [0, 1)
  return (2.0 * u - 1.0) * half_width;
}

double Yaw(const Eigen::Isometry3d& T) { return std::atan2(T.linear()(1, 0), T.linear()(0, 0)); }

}  // namespace

double PaperFitness(const RunSummary& s) {
  return -std::abs(s.distance_x_m) + std::abs(s.deviation_y_m) + (s.fell ? 100.0 : 0.0);
}

void ScoreObjective(const Scenario& scenario, RunSummary& summary) {
  const Objective& objective = scenario.objective;
  if (objective.kind == Objective::Kind::kTurn) {
    summary.progress = objective.turn_sign * summary.heading_change_rad;
    summary.off_course_m = std::hypot(summary.distance_x_m, summary.deviation_y_m);
  } else {
    const double c = std::cos(objective.direction_rad), s = std::sin(objective.direction_rad);
    summary.progress = c * summary.distance_x_m + s * summary.deviation_y_m;
    summary.off_course_m = -s * summary.distance_x_m + c * summary.deviation_y_m;
  }
  const double walked = summary.fell ? summary.fall_time_s : summary.sim_time_s;
  summary.mean_speed_x_mps = walked > 0 ? summary.distance_x_m / walked : 0.0;
  summary.progress_rate = walked > 0 ? summary.progress / walked : 0.0;
  summary.fitness = objective.kind == Objective::Kind::kPaper
                        ? PaperFitness(summary)
                        : -summary.progress + std::abs(summary.off_course_m) + (summary.fell ? 100.0 : 0.0);
}

ClosedLoop::ClosedLoop(std::shared_ptr<const sim::RobotModel> model, const sim::WorldConfig& config)
    : model_(std::move(model)), config_(config) {}

RunSummary ClosedLoop::Run(const Scenario& scenario, Controller& controller, const RunOptions& options) {
  if (scenario.HasParamsSteps())
    throw std::invalid_argument("scenario " + scenario.name +
                                ": commands: expected concrete steps, got \"params\" entries; resolve them "
                                "with loop::ResolveParamsSteps first");
  // The world's sensor noise stream is seeded per run, so a new seed builds a new world; the
  // same seed again restores the world as it was built, so the run repeats exactly. A world
  // that died (non-finite state or an ODE error) is never reused.
  if (!world_ || world_seed_ != options.seed || world_->dead()) {
    world_ = std::make_unique<sim::World>(model_, config_, options.seed);
    world_seed_ = options.seed;
    built_state_ = world_->SaveState();
  } else {
    world_->RestoreState(built_state_);
  }
  sim::World& world = *world_;
  uint64_t beam_rng = options.seed ^ 0xBEA4BEA4BEA4BEA4ull;
  sim::BeamPose beam;
  beam.x_m = scenario.start_x_m + Uniform(beam_rng, scenario.beam_noise_xy_m);
  beam.y_m = scenario.start_y_m + Uniform(beam_rng, scenario.beam_noise_xy_m);
  beam.yaw_rad = scenario.start_yaw_rad + Uniform(beam_rng, scenario.beam_noise_yaw_rad);
  controller.Reset();
  beam.joint_angle_rad = controller.InitialPose();
  world.Beam(beam);
  world.SetJointTargets(beam.joint_angle_rad);

  const sim::GroundTruth start = world.ground_truth();
  double previous_yaw = Yaw(start.T_WT), heading = 0.0;
  RunSummary summary;
  summary.scenario = scenario.name;
  summary.seed = options.seed;
  ControllerOutput out;
  out.q_target = beam.joint_angle_rad;
  out.joint_velocity_radps.assign(out.q_target.size(), 0.0);
  const double seconds = options.seconds >= 0 ? options.seconds : scenario.seconds;
  const long ticks = std::lround(seconds / config_.physics.step_s);
  long after_fall = -1;
  const long settle_ticks = std::lround(options.settle_after_fall_s / config_.physics.step_s);
  Eigen::Vector3d fall_position = start.T_WT.translation();
  Eigen::Vector3d previous_position = start.T_WT.translation();
  double fall_heading = 0.0;
  for (long k = 0; k < ticks; ++k) {
    const double t = static_cast<double>(k) * config_.physics.step_s;
    const StepCommand command = scenario.CommandAt(t);
    controller.Tick(world.sensors(), command, out);
    summary.controller_fault = summary.controller_fault || out.telemetry.fault;
    summary.steps = out.telemetry.step_count;
    world.SetJointTargets(out.q_target);
    world.SetJointVelocityCommands(out.joint_velocity_radps);
    for (const Push& push : scenario.pushes)
      if (t + 1e-9 >= push.at_s && t + 1e-9 < push.at_s + push.duration_s) world.ApplyTorsoForce(push.force_n);
    const sim::StepStatus status = world.Step();
    summary.final_status = status;
    const sim::GroundTruth truth = world.ground_truth();
    const double yaw = Yaw(truth.T_WT);
    heading += std::remainder(yaw - previous_yaw, 2.0 * M_PI);
    previous_yaw = yaw;
    if (!summary.fell) {
      const Eigen::Vector3d d = truth.T_WT.translation() - previous_position;
      summary.body_forward_m += std::cos(yaw) * d.x() + std::sin(yaw) * d.y();
      summary.body_left_m += -std::sin(yaw) * d.x() + std::cos(yaw) * d.y();
    }
    previous_position = truth.T_WT.translation();
    if (options.on_tick)
      options.on_tick(TickView{static_cast<int>(k), world.time_s(), world.sensors(), truth, command, out, &world});
    const bool dead = status == sim::StepStatus::kNonFinite || status == sim::StepStatus::kOdeError;
    if ((world.fallen() || dead) && !summary.fell) {
      summary.fell = true;
      summary.fall_time_s = world.time_s();
      fall_position = truth.T_WT.translation();
      fall_heading = heading;
      after_fall = 0;
    }
    if (summary.fell) {
      if (dead || options.stop_on_fall || after_fall++ >= settle_ticks) break;
    }
  }
  const Eigen::Vector3d end = summary.fell ? fall_position : world.ground_truth().T_WT.translation();
  summary.sim_time_s = world.time_s();
  summary.distance_x_m = end.x() - start.T_WT.translation().x();
  summary.deviation_y_m = end.y() - start.T_WT.translation().y();
  summary.heading_change_rad = summary.fell ? fall_heading : heading;
  ScoreObjective(scenario, summary);
  summary.trajectory_hash = world.trajectory_hash();
  return summary;
}

}  // namespace naowalk::loop
