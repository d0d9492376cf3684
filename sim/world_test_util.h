// Shared by the world's tests (world_test.cc, world_state_test.cc): the shipped Nao models and
// a hash of every sensor reading, for comparing runs tick by tick.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sim/robot_model.h"
#include "sim/trajectory_hash.h"
#include "sim/world.h"

namespace naowalk::sim::testing {

// models/nao_type<type>.urdf, loaded once per type.
inline std::shared_ptr<const RobotModel> Nao(int type = 0) {
  static std::shared_ptr<const RobotModel> models[5];
  if (!models[type])
    models[type] = std::make_shared<const RobotModel>(
        LoadRobotModel(std::string(NAOWALK_SOURCE_DIR) + "/models/nao_type" + std::to_string(type) + ".urdf"));
  return models[type];
}

// A SimSpark agent's servo holding or tracking targets from the perceived angles, for the
// world's own tests (the product's servo is the loop's, tools/loop/servo_stage.h, whose law
// this repeats): v = clamp(40 (target - (q + v_in_flight 0.02)), joint limit).
class HoldServo {
 public:
  explicit HoldServo(const RobotModel& model) {
    for (int joint : model.actuated_joints) limit_.push_back(model.joints[joint].velocity_limit_radps);
    in_flight_.assign(limit_.size(), 0.0);
  }
  void Reset() { std::fill(in_flight_.begin(), in_flight_.end(), 0.0); }
  void Compute(const std::vector<double>& q, const std::vector<double>& target, std::vector<double>& v) {
    v.resize(limit_.size());
    for (size_t i = 0; i < limit_.size(); ++i) {
      double velocity = 40.0 * (target[i] - (q[i] + in_flight_[i] * 0.02));
      if (!std::isfinite(velocity)) velocity = 0.0;
      v[i] = in_flight_[i] = std::clamp(velocity, -limit_[i], limit_[i]);
    }
  }

 private:
  std::vector<double> limit_, in_flight_;
};

// h folded (HashBits, the fold of the world's trajectory hash) over every field of the
// readings, in declaration order.
inline uint64_t SensorHash(uint64_t h, const SensorReadings& s) {
  h = HashBits(h, s.time_s);
  for (double v : s.joint_angle_rad) h = HashBits(h, v);
  for (double v : s.joint_rate_radps) h = HashBits(h, v);
  for (int k = 0; k < 3; ++k) h = HashBits(HashBits(h, s.gyro_T[k]), s.accel_T[k]);
  for (const FootSensor& f : s.feet) {
    h = HashBits(h, f.in_contact ? 1.0 : 0.0);
    for (int k = 0; k < 3; ++k)
      h = HashBits(HashBits(HashBits(HashBits(h, f.force_F[k]), f.cop_F[k]), f.force_W[k]), f.cop_W[k]);
  }
  return h;
}

}  // namespace naowalk::sim::testing
