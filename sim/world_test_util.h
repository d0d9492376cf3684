// Shared by the world's tests (world_test.cc, world_state_test.cc): the shipped Nao models and
// a hash of every sensor reading, for comparing runs tick by tick.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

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
