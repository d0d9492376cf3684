// The world's hashes: the trajectory hash over every body's state after each step, and the
// fingerprints that say which model and configuration a saved state belongs to.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/trajectory_hash.h"
#include "sim/world_internal.h"

namespace naowalk::sim::internal {
namespace {

constexpr double kDivergedSpeed = 1e4;  // m/s or rad/s: anything faster is a blown-up world

// Every number and name of the model that shapes its world, for WorldState::origin.
uint64_t HashModel(const RobotModel& model) {
  uint64_t h = kTrajectoryHashSeed;
  auto text = [&](const std::string& s) {
    for (char c : s) h = HashBits(h, static_cast<double>(c));
    h = HashBits(h, -1.0);
  };
  auto iso = [&](const Eigen::Isometry3d& T) {
    for (int k = 0; k < 16; ++k) h = HashBits(h, T.matrix().data()[k]);
  };
  for (const LinkSpec& link : model.links) {
    text(link.name);
    h = HashBits(h, link.mass_kg);
    for (int k = 0; k < 3; ++k) h = HashBits(h, link.p_LC[k]);
    for (int k = 0; k < 9; ++k) h = HashBits(h, link.I_C.data()[k]);
    for (const CollisionShape& shape : link.collisions) {
      h = HashBits(h, static_cast<double>(shape.kind));
      for (int k = 0; k < 3; ++k) h = HashBits(h, shape.size[k]);
      iso(shape.T_LS);
    }
  }
  for (const JointSpec& joint : model.joints) {
    text(joint.name);
    for (double v : {static_cast<double>(joint.type), static_cast<double>(joint.parent_link),
                     static_cast<double>(joint.child_link), joint.lower_rad, joint.upper_rad,
                     joint.velocity_limit_radps, joint.effort_limit_nm})
      h = HashBits(h, v);
    iso(joint.T_PJ);
    for (int k = 0; k < 3; ++k) h = HashBits(h, joint.axis_J[k]);
  }
  return h;
}

// The first line where two configurations' YAML differ, with its section: "physics.step_s: 0.01".
std::pair<std::string, std::string> FirstYamlDifference(const std::string& a, const std::string& b) {
  size_t ia = 0, ib = 0;
  std::string section;
  auto next_line = [](const std::string& s, size_t& i) {
    if (i >= s.size()) return std::string();
    const size_t end = std::min(s.find('\n', i), s.size());
    std::string line = s.substr(i, end - i);
    i = end + 1;
    return line;
  };
  while (ia < a.size() || ib < b.size()) {
    const std::string la = next_line(a, ia), lb = next_line(b, ib);
    const bool nested = !la.empty() && la[0] == ' ';
    if (la != lb) {
      auto name = [&](const std::string& line) {
        const size_t first = line.find_first_not_of(' ');
        const std::string trimmed = first == std::string::npos ? "(nothing)" : line.substr(first);
        return nested && !section.empty() ? section + "." + trimmed : trimmed;
      };
      return {name(la), name(lb)};
    }
    if (!nested && !la.empty() && la.back() == ':') section = la.substr(0, la.size() - 1);
  }
  return {"", ""};
}

}  // namespace

BodyStateHash HashBodyState(const BodyStateHash& from, dBodyID body) {
  BodyStateHash out = from;
  const dReal* parts[4] = {dBodyGetPosition(body), dBodyGetQuaternion(body), dBodyGetLinearVel(body),
                           dBodyGetAngularVel(body)};
  const int sizes[4] = {3, 4, 3, 3};
  for (int k = 0; k < 4; ++k) {
    for (int c = 0; c < sizes[k]; ++c) {
      const double value = parts[k][c];
      if (!std::isfinite(value) || (k >= 2 && std::abs(value) > kDivergedSpeed)) out.diverged = true;
      out.hash = HashBits(out.hash, value);
    }
  }
  return out;
}

BodyStateHash HashBodyStates(uint64_t h, const std::vector<dBodyID>& bodies) {
  BodyStateHash out{h, false};
  for (dBodyID body : bodies) out = HashBodyState(out, body);
  return out;
}

std::shared_ptr<const WorldStateOrigin> MakeStateOrigin(const RobotModel& model, const WorldConfig& config) {
  auto origin = std::make_shared<WorldStateOrigin>();
  origin->model_name = model.name;
  origin->model_source = model.source;
  origin->link_count = model.links.size();
  origin->joint_count = model.joints.size();
  origin->actuated_count = model.actuated_joints.size();
  origin->model_hash = HashModel(model);
  origin->config_yaml = WorldConfigToYaml(config);
  return origin;
}

void CheckStateOrigin(const WorldStateOrigin& mine, const std::shared_ptr<const WorldStateOrigin>& theirs) {
  const std::string where = "World::RestoreState: ";
  if (!theirs) throw std::invalid_argument(where + "expected a state from World::SaveState, got one without an origin");
  if (theirs.get() == &mine) return;
  const WorldStateOrigin& s = *theirs;
  auto describe = [](const WorldStateOrigin& o) {
    return "\"" + o.model_name + "\" (" + o.model_source + ": " + std::to_string(o.link_count) + " links, " +
           std::to_string(o.joint_count) + " joints, " + std::to_string(o.actuated_count) + " actuated)";
  };
  if (s.model_name != mine.model_name || s.link_count != mine.link_count || s.joint_count != mine.joint_count ||
      s.actuated_count != mine.actuated_count)
    throw ModelError(where + "expected a state of this world's robot model " + describe(mine) + ", got one of " +
                     describe(s));
  if (s.model_hash != mine.model_hash)
    throw ModelError(where + "expected a state of this world's robot model " + describe(mine) +
                     ", got one of a model of the same name and size whose links, shapes, joints or limits differ (" +
                     describe(s) + ")");
  if (s.config_yaml != mine.config_yaml) {
    const auto [theirs_line, mine_line] = FirstYamlDifference(s.config_yaml, mine.config_yaml);
    throw ConfigError(where + "expected a state of this world's configuration, got one of another: " + theirs_line +
                      " in the state, " + mine_line + " in this world");
  }
}

}  // namespace naowalk::sim::internal
