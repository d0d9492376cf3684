#include "tools/loop/controller_registry.h"

#include <map>
#include <stdexcept>

#include "tools/loop/paper_controller.h"
#include "tools/loop/residual_policy_controller.h"
#include "tools/loop/run_task.h"

namespace naowalk::loop {
namespace {

// Holds the paper engine's stand pose with the walk parameters' servo; ignores the command.
class StandController : public Controller {
 public:
  StandController(const sim::RobotModel& model, const walk::WalkParams& params)
      : pose_(PaperWalkController(model, params).InitialPose()),
        servo_{params.servo_kp_per_s, params.servo_latency_compensation} {}
  std::vector<double> InitialPose() const override { return pose_; }
  void Reset() override {}
  void Tick(const sim::SensorReadings&, const StepCommand&, ControllerOutput& out) override {
    for (size_t i = 0; i < pose_.size(); ++i) out.q_target[i] = pose_[i];
    out.telemetry.phase = "stand";
  }
  ServoSettings servo() const override { return servo_; }

 private:
  std::vector<double> pose_;
  ServoSettings servo_;
};

std::map<std::string, ControllerFactory>& Registry() {
  static std::map<std::string, ControllerFactory> registry = {
      {"paper",
       [](const sim::RobotModel& model, const walk::WalkParams& params) -> std::unique_ptr<Controller> {
         return std::make_unique<PaperWalkController>(model, params);
       }},
      {"stand",
       [](const sim::RobotModel& model, const walk::WalkParams& params) -> std::unique_ptr<Controller> {
         return std::make_unique<StandController>(model, params);
       }},
  };
  return registry;
}

}  // namespace

std::vector<std::string> ControllerNames() {
  std::vector<std::string> names;
  for (const auto& [name, factory] : Registry()) names.push_back(name);
  return names;
}

std::unique_ptr<Controller> MakeController(const std::string& name, const sim::RobotModel& model,
                                           const walk::WalkParams& params) {
  const auto it = Registry().find(name);
  if (it == Registry().end()) {
    std::string known;
    for (const std::string& n : ControllerNames()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("controller: expected one of " + known + ", got \"" + name + "\"");
  }
  return it->second(model, params);
}

namespace {

// The player of each task's policies: a controller that plays the policy as its task trained it.
struct PolicyPlayer {
  const char* task;
  const char* under;  // the controller name a policy of this task plays on
  std::unique_ptr<Controller> (*make)(const sim::RobotModel&, const walk::WalkParams&,
                                      std::shared_ptr<const MlpPolicy>);
};

std::unique_ptr<Controller> MakeResidualPlayer(const sim::RobotModel& model, const walk::WalkParams& params,
                                               std::shared_ptr<const MlpPolicy> policy) {
  return std::make_unique<ResidualPolicyController>(model, params, std::move(policy));
}

std::unique_ptr<Controller> MakeRunPlayer(const sim::RobotModel& model, const walk::WalkParams& params,
                                          std::shared_ptr<const MlpPolicy> policy) {
  const RunSettings settings = RunSettingsOf(*policy);
  return std::make_unique<RunController>(model, params, settings, std::move(policy));
}

constexpr PolicyPlayer kPlayers[] = {
    {"walk-residual", "paper", MakeResidualPlayer},
    {"push-residual", "paper", MakeResidualPlayer},
    {"run", "paper", MakeRunPlayer},
};

}  // namespace

std::unique_ptr<Controller> MakeController(const std::string& name, const sim::RobotModel& model,
                                           const walk::WalkParams& params,
                                           const std::shared_ptr<const MlpPolicy>& policy) {
  if (!policy) return MakeController(name, model, params);
  for (const PolicyPlayer& player : kPlayers) {
    if (policy->task() != player.task) continue;
    if (name != player.under)
      throw std::invalid_argument(std::string("controller: expected ") + player.under + " with a policy (a " +
                                  player.task + " policy's player starts from the paper engine's stand), got \"" +
                                  name + "\"");
    return player.make(model, params, policy);
  }
  throw std::invalid_argument(policy->source() + ": task: expected a task with a player, got " + policy->task());
}

void RegisterController(const std::string& name, ControllerFactory factory) { Registry()[name] = std::move(factory); }

}  // namespace naowalk::loop
