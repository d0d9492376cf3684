// A user's controller plugged into naowalk: it shifts the hips from side to side on the spot.
// Everything but Tick() is naowalk's: the simulated Nao, the scenario, the scoring. It needs
// nothing of naowalk's walk engine: the seam (tools/loop/controller.h) passes the scenario's
// command as a loop::StepCommand, which this controller ignores.
#include <cmath>
#include <cstdio>

#include "sim/agent_servo.h"
#include "tools/loop/closed_loop.h"

using namespace naowalk;

class SwayController : public loop::Controller {
 public:
  explicit SwayController(const sim::RobotModel& model) : model_(model), servo_(model, sim::AgentServoSettings{}) {}
  std::vector<double> InitialPose() const override { return Pose(0.0); }
  void Reset() override {
    time_s_ = 0.0;
    servo_.Reset();
  }
  void Tick(const sim::SensorReadings& sensors, const loop::StepCommand&, loop::ControllerOutput& out) override {
    time_s_ = sensors.time_s;
    const std::vector<double> q = Pose(0.06 * std::sin(2.0 * M_PI * 0.5 * time_s_));
    for (size_t i = 0; i < q.size(); ++i) out.q_target[i] = q[i];
    // SimSpark's joints take velocities, one cycle late: naowalk's agent-side servo makes them.
    servo_.Compute(sensors.joint_angle_rad, out.q_target, out.joint_velocity_radps);
    out.telemetry.phase = "sway";
  }

 private:
  // Bent knees, arms down, both hip and ankle rolls tilted by `roll` (rad).
  std::vector<double> Pose(double roll) const {
    std::vector<double> q(model_.actuated_joints.size(), 0.0);
    auto set = [&](const char* joint, double v) { q[model_.FindActuated(joint)] = v; };
    for (const char* side : {"L", "R"}) {
      const std::string s = side;
      set((s + "ShoulderPitch").c_str(), 1.5);
      set((s + "HipPitch").c_str(), -0.4);
      set((s + "KneePitch").c_str(), 0.8);
      set((s + "AnklePitch").c_str(), -0.4);
      set((s + "HipRoll").c_str(), roll);
      set((s + "AnkleRoll").c_str(), -roll);
    }
    return q;
  }
  const sim::RobotModel& model_;
  sim::AgentServo servo_;
  double time_s_ = 0.0;
};

int main() {
  const std::string data = NAOWALK_DATA_DIR;
  auto model = std::make_shared<const sim::RobotModel>(sim::LoadRobotModel(data + "/models/nao_type0.urdf"));
  const loop::Scenario scenario = loop::LoadScenario(data + "/configs/scenarios/stand.yaml");
  SwayController controller(*model);
  loop::ClosedLoop closed_loop(model, sim::WorldConfig{});
  const loop::RunSummary s = closed_loop.Run(scenario, controller, loop::RunOptions{});
  std::printf("fell: %s\nsim_time_s: %.2f\ndeviation_y_m: %.4f\n", s.fell ? "true" : "false", s.sim_time_s,
              s.deviation_y_m);
  return s.fell ? 1 : 0;
}
