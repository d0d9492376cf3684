// Fuzz target: URDF text -> sim::RobotModel -> sim::World, stepped 5 times.
#include <memory>
#include <stdexcept>
#include <string>

#include "sim/robot_model.h"
#include "sim/world.h"
#include "sim/world_config.h"
#include "tests/fuzz/fuzz_targets.h"

namespace naowalk::fuzz {
namespace {

constexpr int kSteps = 5;

// Invariants robot_model.h promises for every model it returns.
void CheckModel(const sim::RobotModel& m) {
  if (m.links.empty()) OracleFailure("urdf: a parsed model has no links");
  const int n_links = static_cast<int>(m.links.size());
  const int n_joints = static_cast<int>(m.joints.size());
  for (int j = 0; j < n_joints; ++j) {
    const sim::JointSpec& joint = m.joints[j];
    if (joint.parent_link < 0 || joint.parent_link >= n_links || joint.child_link <= 0 || joint.child_link >= n_links)
      OracleFailure("urdf: joint '" + joint.name + "' has a link index out of range");
    if (m.links[joint.child_link].parent_joint != j)
      OracleFailure("urdf: joint '" + joint.name + "' is not its child link's parent_joint");
  }
  for (int a : m.actuated_joints)
    if (a < 0 || a >= n_joints || m.joints[a].type == sim::JointType::kFixed)
      OracleFailure("urdf: actuated_joints holds a fixed joint or an index out of range");
}

}  // namespace

int FuzzUrdf(const uint8_t* data, size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  std::shared_ptr<const sim::RobotModel> model;
  std::unique_ptr<sim::World> world;
  try {
    model = std::make_shared<const sim::RobotModel>(sim::ParseRobotModel(xml, "fuzz.urdf"));
    CheckModel(*model);
    world = std::make_unique<sim::World>(model, sim::WorldConfig{}, /*seed=*/1);
  } catch (const sim::ModelError&) {
    return 0;
  } catch (const sim::ConfigError&) {
    return 0;
  } catch (const std::runtime_error&) {
    return 0;
  } catch (const std::invalid_argument&) {
    return 0;
  }
  // Step() is documented never to throw: an exception from here escapes and is a finding.
  for (int i = 0; i < kSteps; ++i) world->Step();
  return 0;
}

}  // namespace naowalk::fuzz

NAOWALK_FUZZ_ENTRY(FuzzUrdf)
