#include "tools/agent/perception.h"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace naowalk::agent {
namespace {

// As sim::World: SimSpark's degrees become radians by dividing by sim::kRadToDeg, so that a
// value the world rounds to SimSpark's 2 decimals and the same value read from a message are
// equal bit for bit.
using sim::kRadToDeg;

constexpr std::string_view kFrpNames[4] = {"lf", "rf", "lf1", "rf1"};

// No perceptor of a robot reads more than this (SimSpark's largest are impact forces of a few
// thousand N); bounding it keeps every sum, norm and rate of the conversion finite.
constexpr double kMaxMagnitude = 1e9;

bool ToNumber(std::string_view text, double* value) {
  const char* end = text.data() + text.size();
  const auto result = std::from_chars(text.data(), end, *value);
  return result.ec == std::errc() && result.ptr == end && std::abs(*value) <= kMaxMagnitude;
}

double Quantize(double value) { return std::round(value * 100.0) / 100.0; }

}  // namespace

bool HasToes(const std::vector<AgentJoint>& joints) {
  for (const AgentJoint& j : joints)
    if (j.perceptor == "llj7" || j.perceptor == "rlj7") return true;
  return false;
}

const char* TrainerTeamName(TeamSide side) { return side == TeamSide::kRight ? "Right" : "Left"; }

std::vector<AgentJoint> MapJoints(const sim::RobotModel& model, const std::vector<loop::JointMapEntry>& map,
                                  const std::string& map_source) {
  std::vector<AgentJoint> joints;
  for (int index : model.actuated_joints) {
    const sim::JointSpec& spec = model.joints[static_cast<size_t>(index)];
    const loop::JointMapEntry* entry = nullptr;
    for (const loop::JointMapEntry& e : map)
      if (e.joint == spec.name) entry = &e;
    if (!entry)
      throw std::invalid_argument(map_source + ": expected a row for joint " + spec.name + " of " + model.source +
                                  ", found none");
    joints.push_back({spec.name, entry->perceptor, entry->effector, entry->sign, spec.velocity_limit_radps});
  }
  return joints;
}

PerceptionParser::PerceptionParser(std::vector<AgentJoint> joints, bool has_toes)
    : joints_(std::move(joints)), has_toes_(has_toes), hj_seen_(joints_.size(), 0) {}

bool PerceptionParser::Fail(const SexpNode& at, std::string_view element, std::string_view id,
                            const std::string& expected) {
  error_ = std::string(element) + (id.empty() ? "" : " ") + std::string(id) + ": expected " + expected + ", found \"" +
           Excerpt(text_, at.offset) + "\"";
  return false;
}

bool PerceptionParser::ReadNumbers(const SexpNode& list, std::string_view key, int count, double* values,
                                   std::string_view element, std::string_view id) {
  bool ok = list.is_list && ListName(sexp_, list) == key;
  int item = ok ? sexp_.node(list.first_child).next : -1;
  for (int k = 0; ok && k < count; ++k) {
    ok = item >= 0 && !sexp_.node(item).is_list && ToNumber(sexp_.node(item).atom, &values[k]);
    if (ok) item = sexp_.node(item).next;
  }
  if (ok && item < 0) return true;
  return Fail(list, element, id,
              "(" + std::string(key) + (count == 1 ? " X" : " X Y Z") + ") with finite numbers (|x| <= 1e9)");
}

bool PerceptionParser::Parse(std::string_view message, Perception& out) {
  text_ = message;
  error_.clear();
  if (!sexp_.Parse(message)) {
    error_ = sexp_.error();
    return false;
  }
  out.hinge_deg.resize(joints_.size());
  for (FrpReading& f : out.frp) f = FrpReading{};
  out.has_pose = false;
  out.pose_on_torso = false;
  out.side = TeamSide::kUnknown;
  std::fill(hj_seen_.begin(), hj_seen_.end(), 0);
  bool seen_time = false, seen_gyr = false, seen_acc = false, seen_hj = false;
  for (int i = sexp_.first_top(); i >= 0; i = sexp_.node(i).next) {
    const SexpNode& list = sexp_.node(i);
    const std::string_view name = ListName(sexp_, list);
    if (name.empty()) return Fail(list, "message", "", "a list that starts with a name");
    bool* seen = name == "time" ? &seen_time : name == "GYR" ? &seen_gyr : name == "ACC" ? &seen_acc : nullptr;
    if (seen && *seen) return Fail(list, name, "", "one " + std::string(name) + " per message");
    if (seen) *seen = true;
    if (!ParseElement(list, out, &seen_hj)) return false;
  }
  const SexpNode& start = sexp_.node(0);
  if (!seen_time) return Fail(start, "message", "", "(time (now X))");
  if (!seen_gyr) return Fail(start, "message", "", "(GYR (n torso) (rt X Y Z))");
  if (!seen_acc) return Fail(start, "message", "", "(ACC (n torso) (a X Y Z))");
  for (size_t j = 0; j < joints_.size(); ++j)
    if (!hj_seen_[j])
      return Fail(start, "message", "", "(HJ (n " + joints_[j].perceptor + ") (ax X)) for " + joints_[j].name);
  return true;
}

bool PerceptionParser::ParseElement(const SexpNode& list, Perception& out, bool* seen_hj) {
  const std::string_view name = ListName(sexp_, list);
  const int first_item = sexp_.node(list.first_child).next;
  if (name == "time") {
    if (first_item < 0 || sexp_.node(first_item).next >= 0) return Fail(list, "time", "", "(time (now X))");
    return ReadNumbers(sexp_.node(first_item), "now", 1, &out.now_s, "time", "");
  }
  if (name == "See") {
    // Only the robot's own pose is read; the rest of what it sees is skipped.
    bool has_pos = false, has_orien = false;
    Eigen::Vector3d pos;
    double orien = 0.0;
    for (int item = first_item; item >= 0; item = sexp_.node(item).next) {
      const SexpNode& sub = sexp_.node(item);
      const std::string_view sub_name = ListName(sexp_, sub);
      if (sub_name == "mypos") {
        if (!ReadNumbers(sub, "mypos", 3, pos.data(), "See", "mypos")) return false;
        has_pos = true;
      } else if (sub_name == "myorien") {
        if (!ReadNumbers(sub, "myorien", 1, &orien, "See", "myorien")) return false;
        has_orien = true;
      }
    }
    if (has_pos && has_orien && !out.has_pose) {
      out.has_pose = true;
      out.pose_on_torso = !*seen_hj;
      out.mypos_m = pos;
      out.myorien_deg = orien;
    }
    return true;
  }
  if (name == "GS") {
    // The game state; only the team's side is read: (team left) or (team right).
    for (int item = first_item; item >= 0; item = sexp_.node(item).next) {
      const SexpNode& sub = sexp_.node(item);
      if (ListName(sexp_, sub) != "team") continue;
      const int side = sexp_.node(sub.first_child).next;
      const std::string_view atom =
          side >= 0 && !sexp_.node(side).is_list && sexp_.node(side).next < 0 ? sexp_.node(side).atom : "";
      if (atom != "left" && atom != "right") return Fail(sub, "GS", "team", "(team left) or (team right)");
      out.side = atom == "left" ? TeamSide::kLeft : TeamSide::kRight;
    }
    return true;
  }
  const bool gyr = name == "GYR", acc = name == "ACC", hj = name == "HJ", frp = name == "FRP";
  if (!gyr && !acc && !hj && !frp) return true;  // GS, hear and what later servers add

  // (NAME (n ID) (KEY X ...) ...): the id first, then each value list in SimSpark's order.
  if (first_item < 0) return Fail(list, name, "", "(n NAME) after " + std::string(name));
  const SexpNode& id_list = sexp_.node(first_item);
  const int id_atom = id_list.is_list && ListName(sexp_, id_list) == "n" ? sexp_.node(id_list.first_child).next : -1;
  if (id_atom < 0 || sexp_.node(id_atom).is_list || sexp_.node(id_atom).next >= 0)
    return Fail(id_list, name, "", "(n NAME)");
  const std::string_view id = sexp_.node(id_atom).atom;
  const int values = id_list.next;
  if (gyr || acc) {
    if (values < 0 || sexp_.node(values).next >= 0)
      return Fail(list, name, id, gyr ? "(GYR (n NAME) (rt X Y Z))" : "(ACC (n NAME) (a X Y Z))");
    return gyr ? ReadNumbers(sexp_.node(values), "rt", 3, out.gyr_degps.data(), name, id)
               : ReadNumbers(sexp_.node(values), "a", 3, out.acc_mps2.data(), name, id);
  }
  if (hj) {
    *seen_hj = true;
    size_t j = 0;
    while (j < joints_.size() && joints_[j].perceptor != id) ++j;
    if (j == joints_.size()) return Fail(id_list, name, id, "a hinge perceptor of this robot type");
    if (hj_seen_[j]) return Fail(list, name, id, "one HJ " + std::string(id) + " per message");
    hj_seen_[j] = 1;
    if (values < 0 || sexp_.node(values).next >= 0) return Fail(list, name, id, "(HJ (n NAME) (ax X))");
    return ReadNumbers(sexp_.node(values), "ax", 1, &out.hinge_deg[j], name, id);
  }
  size_t f = 0;
  while (f < 4 && kFrpNames[f] != id) ++f;
  if (f == 4 || (f >= 2 && !has_toes_))
    return Fail(id_list, name, id, has_toes_ ? "lf, rf, lf1 or rf1" : "lf or rf (this robot type has no toes)");
  FrpReading& r = out.frp[f];
  if (r.present) return Fail(list, name, id, "one FRP " + std::string(id) + " per message");
  const int force = values >= 0 ? sexp_.node(values).next : -1;
  if (force < 0 || sexp_.node(force).next >= 0) return Fail(list, name, id, "(FRP (n NAME) (c X Y Z) (f X Y Z))");
  if (!ReadNumbers(sexp_.node(values), "c", 3, r.c_m.data(), name, id)) return false;
  if (!ReadNumbers(sexp_.node(force), "f", 3, r.f_n.data(), name, id)) return false;
  r.present = true;
  return true;
}

SensorConversion::SensorConversion(const sim::RobotModel& model, const std::vector<AgentJoint>& joints,
                                   const sim::SensorConfig& sensors, double step_s)
    : step_s_(step_s), previous_angle_(joints.size(), 0.0) {
  for (const AgentJoint& j : joints) sign_.push_back(j.sign);
  for (int side = 0; side < 2; ++side) {
    const int foot = model.FindLink(sensors.foot_links[static_cast<size_t>(side)]);
    // SimSpark's body sits at the link's centre of mass: its <inertial> origin.
    foot_centre_[static_cast<size_t>(side)] =
        model.LinkCentre(sensors.foot_links[static_cast<size_t>(side)], "foot link");
    // A toe is a link hinged to the foot (type 4's ltoe/rtoe).
    for (size_t a = 0; a < model.actuated_joints.size(); ++a) {
      const sim::JointSpec& joint = model.joints[static_cast<size_t>(model.actuated_joints[a])];
      if (joint.parent_link != foot) continue;
      Toe& toe = toe_[static_cast<size_t>(side)];
      toe.actuated = static_cast<int>(a);
      toe.T_FJ = joint.T_PJ;
      toe.axis_J = joint.axis_J;
      toe.centre_L = model.links[static_cast<size_t>(joint.child_link)].p_LC;
    }
  }
}

void SensorConversion::ResetRates(const std::vector<double>& angles_rad) {
  for (size_t i = 0; i < previous_angle_.size() && i < angles_rad.size(); ++i) previous_angle_[i] = angles_rad[i];
  have_previous_ = true;
}

void SensorConversion::Convert(const Perception& p, double time_s, sim::SensorReadings& out) {
  const size_t n = sign_.size();
  out.joint_angle_rad.resize(n);
  out.joint_rate_radps.resize(n);
  out.time_s = time_s;
  for (size_t i = 0; i < n; ++i) {
    const double q = sign_[i] * p.hinge_deg[i] / kRadToDeg;
    out.joint_angle_rad[i] = q;
    out.joint_rate_radps[i] = have_previous_ ? (q - previous_angle_[i]) / step_s_ : 0.0;
    previous_angle_[i] = q;
  }
  have_previous_ = true;
  out.gyro_T = FromSimSparkFrame(p.gyr_degps) / kRadToDeg;
  out.accel_T = FromSimSparkFrame(p.acc_mps2);
  for (int side = 0; side < 2; ++side) {
    const size_t s = static_cast<size_t>(side);
    sim::FootSensor& foot = out.feet[s];
    const FrpReading& sole = p.frp[s];
    const FrpReading& toe = p.frp[s + 2];
    const Toe& toe_joint = toe_[s];
    foot.force_W.setZero();
    foot.cop_W.setZero();
    foot.in_contact = sole.present || (toe.present && toe_joint.actuated >= 0);
    if (!foot.in_contact) {
      foot.force_F.setZero();
      foot.cop_F.setZero();
      continue;
    }
    if (sole.present && !(toe.present && toe_joint.actuated >= 0)) {
      // One FRP: its centre about the foot body's centre, put back in the link frame as the
      // world puts it (sim::Perceive): x and y on the link frame's grid, where the centre's x
      // and y lie; z the centre plus the offset. The two then agree to the bit.
      const Eigen::Vector3d f = FromSimSparkFrame(sole.f_n);
      const Eigen::Vector3d c = FromSimSparkFrame(sole.c_m) + foot_centre_[s];
      for (int k = 0; k < 3; ++k) foot.force_F[k] = Quantize(f[k]);
      foot.cop_F = Eigen::Vector3d(Quantize(c.x()), Quantize(c.y()), c.z());
      continue;
    }
    Eigen::Vector3d force = Eigen::Vector3d::Zero(), moment = Eigen::Vector3d::Zero();
    double weight = 0.0;
    if (sole.present) {
      const Eigen::Vector3d f = FromSimSparkFrame(sole.f_n);
      force += f;
      moment += f.norm() * (FromSimSparkFrame(sole.c_m) + foot_centre_[s]);
      weight += f.norm();
    }
    if (toe.present && toe_joint.actuated >= 0) {
      Eigen::Isometry3d T_FT = toe_joint.T_FJ;
      T_FT.rotate(Eigen::AngleAxisd(out.joint_angle_rad[static_cast<size_t>(toe_joint.actuated)], toe_joint.axis_J));
      const Eigen::Vector3d f = T_FT.linear() * FromSimSparkFrame(toe.f_n);
      force += f;
      moment += f.norm() * (T_FT * (FromSimSparkFrame(toe.c_m) + toe_joint.centre_L));
      weight += f.norm();
    }
    // As the world: the force on SimSpark's 2-decimal grid; a foot whose contacts carry no
    // force keeps its last centre.
    for (int k = 0; k < 3; ++k) foot.force_F[k] = Quantize(force[k]);
    if (weight > 0) foot.cop_F = moment / weight;
  }
}

}  // namespace naowalk::agent
