#include "tools/loop/episode.h"

#include <cmath>
#include <stdexcept>

#include "sim/format_double.h"
#include "sim/splitmix64.h"

namespace naowalk::loop {
namespace {

// Uniform in [-half_width, half_width) from a SplitMix64 stream.
double Uniform(uint64_t& state, double half_width) {
  return (2.0 * sim::UniformFromSplitMix64(state) - 1.0) * half_width;
}

double Yaw(const Eigen::Isometry3d& T) { return std::atan2(T.linear()(1, 0), T.linear()(0, 0)); }

bool Dead(sim::StepStatus status) {
  return status == sim::StepStatus::kNonFinite || status == sim::StepStatus::kOdeError;
}

// The episode's beam: the scenario's start plus the beam noise of the seed (its own stream, so
// that the world's sensor noise and the beam never share draws).
sim::BeamPose NoisyBeam(const Scenario& scenario, uint64_t seed) {
  uint64_t beam_rng = seed ^ 0xBEA4BEA4BEA4BEA4ull;
  sim::BeamPose beam;
  beam.x_m = scenario.start_x_m + Uniform(beam_rng, scenario.beam_noise_xy_m);
  beam.y_m = scenario.start_y_m + Uniform(beam_rng, scenario.beam_noise_xy_m);
  beam.yaw_rad = scenario.start_yaw_rad + Uniform(beam_rng, scenario.beam_noise_yaw_rad);
  return beam;
}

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

// ---- Episode ----

Episode::Episode(Backend& backend, const Scenario& scenario, Controller& controller, const sim::RobotModel& model)
    : backend_(backend), scenario_(scenario), controller_(controller), servo_(model, controller.servo()) {
  if (scenario.HasParamsSteps())
    throw std::invalid_argument("scenario " + scenario.name +
                                ": commands: expected concrete steps, got \"params\" entries; resolve them "
                                "with loop::ResolveParamsSteps first");
  if (!scenario.pushes.empty() && !backend.can_push())
    throw std::invalid_argument("scenario " + scenario.name + ": pushes: expected a backend that can push, got " +
                                backend.name() + ", which cannot (" + std::to_string(scenario.pushes.size()) +
                                " push(es) would not be given)");
  for (size_t i = 0; i < scenario.pushes.size(); ++i)
    if (!IsWholeTicks(scenario.pushes[i].duration_s))
      throw std::invalid_argument("scenario " + scenario.name + ": pushes[" + std::to_string(i) +
                                  "].duration_s: expected " + WholeTicksExpected() + ", got " +
                                  FormatDouble(scenario.pushes[i].duration_s));
}

bool Episode::Reset(uint64_t seed, const EpisodeOptions& options) {
  options_ = options;
  sim::BeamPose beam = NoisyBeam(scenario_, seed);
  controller_.Reset();
  servo_.Reset();
  beam.joint_angle_rad = controller_.InitialPose();
  summary_ = RunSummary{};
  summary_.scenario = scenario_.name;
  summary_.seed = seed;
  out_ = ControllerOutput{};
  out_.q_target = beam.joint_angle_rad;
  out_.joint_velocity_radps.assign(out_.q_target.size(), 0.0);
  velocity_.assign(out_.q_target.size(), 0.0);
  tick_ = 0;
  after_fall_ = -1;
  heading_ = fall_heading_ = 0.0;
  have_start_ = false;
  const double seconds = options.seconds >= 0 ? options.seconds : scenario_.seconds;
  ticks_ = std::lround(seconds / kControlPeriodS);
  settle_ticks_ = std::lround(options.settle_after_fall_s / kControlPeriodS);
  const bool started = backend_.Start(seed, beam, servo_);
  over_ = !started || ticks_ <= 0;
  return started;
}

StepCommand Episode::Command() const { return scenario_.CommandAt(backend_.sensors().time_s); }

void Episode::Think(const StepCommand& command) {
  command_ = command;
  controller_.Tick(backend_.sensors(), command, out_);
  summary_.controller_fault = summary_.controller_fault || out_.telemetry.fault;
  summary_.steps = out_.telemetry.step_count;
}

bool Episode::Act() {
  if (over_) return false;
  const double t = backend_.sensors().time_s;
  servo_.Compute(backend_.sensors().joint_angle_rad, out_, velocity_);
  backend_.Send(out_, velocity_);
  if (!have_start_) {  // a server backend may know the start only from the first reply
    start_ = previous_position_ = fall_position_ = backend_.truth().T_WT.translation();
    previous_yaw_ = backend_.heading_rad();
    have_start_ = true;
  }
  for (const Push& push : scenario_.pushes)
    if (t + 1e-9 >= push.at_s && t + 1e-9 < push.at_s + push.duration_s) backend_.Push(push.force_n);
  const sim::StepStatus status = backend_.Step();
  if (backend_.failed()) {
    over_ = true;
    return false;
  }
  summary_.final_status = status;
  const sim::GroundTruth& truth = backend_.truth();
  const double yaw = backend_.heading_rad();
  heading_ += std::remainder(yaw - previous_yaw_, 2.0 * M_PI);
  previous_yaw_ = yaw;
  if (!summary_.fell) {
    const Eigen::Vector3d d = truth.T_WT.translation() - previous_position_;
    summary_.body_forward_m += std::cos(yaw) * d.x() + std::sin(yaw) * d.y();
    summary_.body_left_m += -std::sin(yaw) * d.x() + std::cos(yaw) * d.y();
  }
  previous_position_ = truth.T_WT.translation();
  summary_.sim_time_s = backend_.time_s();
  if (options_.on_tick)
    options_.on_tick(TickView{static_cast<int>(tick_), backend_.time_s(), backend_.sensors(), truth, command_, out_,
                              backend_.world()});
  ++tick_;
  const bool dead = Dead(status);
  if ((backend_.fallen() || dead) && !summary_.fell) {
    summary_.fell = true;
    summary_.fall_time_s = backend_.time_s();
    fall_position_ = truth.T_WT.translation();
    fall_heading_ = heading_;
    after_fall_ = 0;
  }
  if (summary_.fell && (dead || options_.stop_on_fall || after_fall_++ >= settle_ticks_)) over_ = true;
  if (tick_ >= ticks_) over_ = true;
  return !over_;
}

RunSummary Episode::Summary() const {
  RunSummary s = summary_;
  const Eigen::Vector3d end = s.fell ? fall_position_ : previous_position_;
  s.distance_x_m = end.x() - start_.x();
  s.deviation_y_m = end.y() - start_.y();
  s.heading_change_rad = s.fell ? fall_heading_ : heading_;
  ScoreObjective(scenario_, s);
  s.trajectory_hash = backend_.trajectory_hash();
  return s;
}

RunSummary Episode::Run(uint64_t seed, const EpisodeOptions& options) {
  Reset(seed, options);
  while (!over_ && Tick()) {
  }
  return Summary();
}

// ---- WorldBackend ----

WorldBackend::WorldBackend(std::shared_ptr<const sim::RobotModel> model, const sim::WorldConfig& config)
    : model_(std::move(model)), config_(config) {}

void WorldBackend::BuildWorld(uint64_t seed) {
  if (!world_ || world_seed_ != seed || world_->dead()) {
    world_ = std::make_unique<sim::World>(model_, config_, seed);
    world_seed_ = seed;
    built_state_ = world_->SaveState();
  } else {
    world_->RestoreState(built_state_);
  }
}

bool WorldBackend::Start(uint64_t seed, const sim::BeamPose& beam, ServoStage&) {
  BuildWorld(seed);
  world_->Beam(beam);
  world_->SetJointTargets(beam.joint_angle_rad);
  truth_ = world_->ground_truth();
  return true;
}

void WorldBackend::Send(const ControllerOutput& out, const std::vector<double>& velocity_radps) {
  world_->SetJointTargets(out.q_target);
  world_->SetJointVelocityCommands(velocity_radps);
}

sim::StepStatus WorldBackend::Step() {
  const sim::StepStatus status = world_->Step();
  truth_ = world_->ground_truth();
  return status;
}

double WorldBackend::heading_rad() const { return Yaw(truth_.T_WT); }

}  // namespace naowalk::loop
