// The paper's walk engine (walk::WalkEngine) as a loop::Controller for a SimSpark Nao model:
// maps joints by name, converts the foot sensors to the sole frame, fills telemetry, and asks
// the loop's servo stage for its walk parameters' servo_kp_per_s and
// servo_latency_compensation. The loop's StepCommand becomes the engine's walk::WalkCommand
// (ToWalkCommand).
#pragma once

#include <array>

#include "tools/loop/controller.h"
#include "tools/loop/walk_params_file.h"  // the paper controller's users load its parameters
#include "walk/engine.h"

namespace naowalk::loop {

// The engine's leg geometry (walk::LegGeometry) of the model: that of the first SimSpark robot
// type, `preferred_type` tried first, whose sole poses match the model's at a few leg poses
// (types 0 and 2 share their legs). Throws std::invalid_argument naming the model when none
// does or a Nao leg joint or foot link is missing.
walk::LegGeometry LegGeometryOfModel(const sim::RobotModel& model, int preferred_type);

// The same walk flag and step (m, m, rad), in the engine's type.
walk::WalkCommand ToWalkCommand(const StepCommand& command);

class PaperWalkController : public Controller {
 public:
  // The engine's geometry, and so params.robot_type, comes from the model (LegGeometryOfModel).
  // Throws std::invalid_argument when the model lacks one of the 22 Nao joints or is no Nao
  // type, or the params are out of range.
  PaperWalkController(const sim::RobotModel& model, const walk::WalkParams& params);

  std::vector<double> InitialPose() const override;
  void Reset() override;
  void Tick(const sim::SensorReadings& sensors, const StepCommand& command, ControllerOutput& out) override;
  ServoSettings servo() const override { return servo_; }

  const walk::EngineOutput& last_output() const { return last_; }

 private:
  walk::LegGeometry geometry_;
  walk::WalkEngine engine_;
  ServoSettings servo_;
  std::array<int, walk::kJointCount> model_index_{};  // walk joint -> actuated index
  size_t actuated_count_ = 0;
  walk::EngineOutput last_;
};

}  // namespace naowalk::loop
