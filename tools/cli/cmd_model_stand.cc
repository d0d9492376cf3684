// naowalk model, naowalk stand.
#include <chrono>
#include <cstdio>
#include <memory>
#include <vector>

#include "sim/world.h"
#include "tools/cli/commands.h"
#include "tools/common/atomic_file.h"
#include "tools/common/data_dir.h"
#include "tools/common/summary.h"
#include "tools/loop/servo_stage.h"

namespace naowalk::cli {

namespace {

// --urdf F or --robot-type N (not both).
void AddModelOptions(CommandLine& c) {
  c.AddText("urdf", "F", "URDF file (default models/nao_type0.urdf)")
      .AddInteger("robot-type", "N", "models/nao_type<N>.urdf, N in 0..4", 0, 4)
      .Exclusive("urdf", "robot-type");
}

std::string ModelPathFrom(const CommandLine& a) {
  if (auto urdf = a.OptionalString("urdf")) return *urdf;
  return DefaultModelPath(static_cast<int>(a.Integer("robot-type", 0)));
}

// Arms hanging at the sides, legs straight: the pose "naowalk stand" holds.
std::vector<double> StandingPose(const sim::RobotModel& model) {
  std::vector<double> q(model.actuated_joints.size(), 0.0);
  const double arm_down = 1.5708;  // ShoulderPitch +90 deg: arm along the body
  for (const char* name : {"LShoulderPitch", "RShoulderPitch"}) {
    const int i = model.FindActuated(name);
    if (i >= 0) q[i] = arm_down;
  }
  return q;
}

}  // namespace

CommandLine ModelCommandLine() {
  CommandLine c("model", "[--urdf F | --robot-type N] [--json OUT]",
                "Loads a robot model and prints its links, joints, mass and centre of mass.");
  AddModelOptions(c);
  c.AddText("json", "OUT", "the summary as JSON (- for standard output)");
  return c;
}

CommandLine StandCommandLine() {
  CommandLine c("stand", "[options]", "Holds the robot standing in the simulated world and prints where it ends up.");
  c.AddNumber("seconds", "S", "simulated time in s (default 10)", 0.0, 36000.0)
      .AddText("config", "F", "world YAML (physics, servos, sensors)");
  AddTimingOption(c);
  c.AddInteger("seed", "N", "seed of every random draw (default 1)", 0, 1LL << 62)
      .AddText("json", "OUT", "the summary as JSON (- for standard output)");
  AddModelOptions(c);
  return c;
}

int RunModel(const CommandLine& a) {
  CheckOutputOptions(a, {"json"});
  const sim::RobotModel model = sim::LoadRobotModel(ModelPathFrom(a));
  const std::vector<double> zero(model.actuated_joints.size(), 0.0);
  const auto poses = model.LinkPosesInRoot(zero);
  const Eigen::Vector3d com = model.ComInRoot(zero);
  // Lowest collision point below the root frame at the zero pose = standing torso height.
  double lowest = 0.0;
  for (size_t i = 0; i < model.links.size(); ++i)
    for (const auto& shape : model.links[i].collisions) {
      if (shape.kind != sim::ShapeKind::kBox) continue;
      const Eigen::Isometry3d T = poses[i] * shape.T_LS;
      for (int corner = 0; corner < 8; ++corner) {
        const Eigen::Vector3d c((corner & 1 ? 0.5 : -0.5) * shape.size.x(), (corner & 2 ? 0.5 : -0.5) * shape.size.y(),
                                (corner & 4 ? 0.5 : -0.5) * shape.size.z());
        lowest = std::min(lowest, (T * c).z());
      }
    }
  common::Summary s;
  s.Add("model", model.name);
  s.Add("source", model.source);
  s.Add("links", static_cast<long long>(model.links.size()));
  s.Add("joints", static_cast<long long>(model.joints.size()));
  s.Add("actuated_joints", static_cast<long long>(model.actuated_joints.size()));
  s.Add("total_mass_kg", model.total_mass_kg);
  s.Add("com_zero_pose_m", std::vector<double>{com.x(), com.y(), com.z()});
  s.Add("torso_height_standing_m", -lowest);
  PrintSummary(a, s);
  return 0;
}

int RunStand(const CommandLine& a) {
  const double seconds = a.Number("seconds", 10.0);
  const uint64_t seed = static_cast<uint64_t>(a.Integer("seed", 1));
  CheckOutputOptions(a, {"json"});
  sim::WorldConfig config = a.Has("config") ? sim::LoadWorldConfig(ConfigOption(a, "config")) : sim::WorldConfig{};
  ApplyTimingOption(a, config);
  auto model = std::make_shared<const sim::RobotModel>(sim::LoadRobotModel(ModelPathFrom(a)));
  sim::World world(model, config, seed);
  sim::BeamPose beam;
  beam.joint_angle_rad = StandingPose(*model);
  world.Beam(beam);
  world.SetJointTargets(beam.joint_angle_rad);            // the ideal timing's in-world servo
  loop::ServoStage servo(*model, loop::ServoSettings{});  // SimSpark timing: the agent's
  std::vector<double> velocities;

  const auto start = std::chrono::steady_clock::now();
  const long steps = std::lround(seconds / config.physics.step_s);
  sim::StepStatus status = sim::StepStatus::kOk;
  double force_sum = 0.0;
  for (long k = 0; k < steps; ++k) {
    servo.Compute(world.sensors().joint_angle_rad, beam.joint_angle_rad, velocities);
    world.SetJointVelocityCommands(velocities);
    status = world.Step();
    if (status == sim::StepStatus::kNonFinite || status == sim::StepStatus::kOdeError) break;
  }
  const auto& feet = world.sensors().feet;
  force_sum = feet[0].force_W.z() + feet[1].force_W.z();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const sim::GroundTruth truth = world.ground_truth();
  common::Summary s;
  s.Add("status", sim::ToString(status));
  s.Add("fell", world.fallen());
  s.Add("sim_time_s", world.time_s());
  s.Add("torso_height_m", truth.T_WT.translation().z());
  s.Add("foot_force_sum_n", force_sum);
  s.Add("weight_n", model->total_mass_kg * -config.physics.gravity_mps2);
  s.Add("seed", static_cast<long long>(seed));
  s.Add("wall_time_s", wall);
  s.Add("realtime_factor", wall > 0 ? world.time_s() / wall : 0.0);
  s.AddHash("trajectory_hash", world.trajectory_hash());
  PrintSummary(a, s);
  return status == sim::StepStatus::kNonFinite || status == sim::StepStatus::kOdeError ? 1 : 0;
}

}  // namespace naowalk::cli
