// A user's controller plugged into naowalk: it shifts the hips from side to side on the spot.
// Everything but Tick() is naowalk's: the simulated Nao, the scenario, the loop's servo stage
// (which turns the targets into SimSpark's joint velocities), the scoring. It needs nothing of
// naowalk's walk engine: the seam (tools/loop/controller.h) passes the scenario's command as a
// loop::StepCommand, which this controller ignores. It registers itself by name, as a program
// adds its controllers to the ones naowalk ships (tools/loop/controller_registry.h).
#include <cmath>
#include <cstdio>

#include "tools/loop/closed_loop.h"
#include "tools/loop/controller_registry.h"

using namespace naowalk;

class SwayController : public loop::Controller {
 public:
  explicit SwayController(const sim::RobotModel& model) : model_(model) {}
  std::vector<double> InitialPose() const override { return Pose(0.0); }
  void Reset() override { time_s_ = 0.0; }
  void Tick(const sim::SensorReadings& sensors, const loop::StepCommand&, loop::ControllerOutput& out) override {
    time_s_ = sensors.time_s;
    const std::vector<double> q = Pose(0.06 * std::sin(2.0 * M_PI * 0.5 * time_s_));
    for (size_t i = 0; i < q.size(); ++i) out.q_target[i] = q[i];
    out.telemetry.phase = "sway";
  }
  // The loop's servo for these targets: the default gain, 40 /s, with latency compensation.
  loop::ServoSettings servo() const override { return {40.0, true}; }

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
  double time_s_ = 0.0;
};

int main() {
  const std::string data = NAOWALK_DATA_DIR;
  auto model = std::make_shared<const sim::RobotModel>(sim::LoadRobotModel(data + "/models/nao_type0.urdf"));
  const loop::Scenario scenario = loop::LoadScenario(data + "/configs/scenarios/stand.yaml");
  loop::RegisterController("sway", [](const sim::RobotModel& m, const walk::WalkParams&) {
    return std::unique_ptr<loop::Controller>(new SwayController(m));
  });
  const std::unique_ptr<loop::Controller> controller = loop::MakeController("sway", *model, walk::WalkParams{});
  loop::ClosedLoop closed_loop(model, sim::WorldConfig{});
  const loop::RunSummary s = closed_loop.Run(scenario, *controller, loop::RunOptions{});
  std::printf("fell: %s\nsim_time_s: %.2f\ndeviation_y_m: %.4f\n", s.fell ? "true" : "false", s.sim_time_s,
              s.deviation_y_m);
  return s.fell ? 1 : 0;
}
