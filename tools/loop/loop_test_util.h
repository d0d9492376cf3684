// Shared by the loop's tests: the source tree's configs/ and the type-0 Nao, loaded once.
#pragma once

#include <memory>
#include <string>

#include "sim/robot_model.h"

namespace naowalk::loop::testing {

inline const std::string kConfigs = std::string(NAOWALK_SOURCE_DIR) + "/configs";

inline std::shared_ptr<const sim::RobotModel> Nao() {
  static auto model = std::make_shared<const sim::RobotModel>(
      sim::LoadRobotModel(std::string(NAOWALK_SOURCE_DIR) + "/models/nao_type0.urdf"));
  return model;
}

}  // namespace naowalk::loop::testing
