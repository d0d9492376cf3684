// Setting and reading the world's state: Beam(), the ball, the exact SaveState()/RestoreState()
// (with the search for a quaternion ODE keeps bit for bit), the ground truth and the scene
// snapshot.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/scene_from_pose.h"
#include "sim/trajectory_hash.h"
#include "sim/world_internal.h"

namespace naowalk::sim {
namespace {

using internal::FromOde;
using internal::Vec;

// ODE keeps a body's orientation as a normalised quaternion, and dBodySetQuaternion
// normalises its input again, which moves about a third of such quaternions by an ulp. A
// preimage: q scaled by c slightly off 1 (then by factors in (0.55, 1.9)), each component then
// nudged by a few ulps until it maps back to q under the normalisation factor; dNormalize4 (the
// routine dBodySetQuaternion uses) checks each candidate. False if none is found.
bool NormalisesTo(const dReal* x, const std::array<double, 4>& q) {
  dQuaternion y = {x[0], x[1], x[2], x[3]};
  dNormalize4(y);
  return std::memcmp(y, q.data(), sizeof(y)) == 0;
}

bool TryScaledPreimage(const std::array<double, 4>& q, double c, dQuaternion x) {
  for (int i = 0; i < 4; ++i) x[i] = q[i] * c;
  for (int round = 0; round < 6; ++round) {
    const double s = 1.0 / std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3]);
    bool changed = false;
    for (int i = 0; i < 4; ++i) {
      if (x[i] * s == q[i]) continue;
      double lo = x[i], hi = x[i];
      bool found = false;
      for (int d = 0; d < 4 && !found; ++d) {
        lo = std::nextafter(lo, -HUGE_VAL);
        hi = std::nextafter(hi, HUGE_VAL);
        if (lo * s == q[i] || hi * s == q[i]) {
          x[i] = lo * s == q[i] ? lo : hi;
          found = true;
        }
      }
      if (!found) return false;
      changed = true;
    }
    if (!changed) break;
  }
  return NormalisesTo(x, q);
}

bool QuaternionPreimage(const std::array<double, 4>& q, dQuaternion x) {
  for (int i = 0; i < 4; ++i) x[i] = q[i];
  if (NormalisesTo(x, q)) return true;
  constexpr int kTrials = 64;
  for (int t = 1; t <= kTrials; ++t) {
    const double c = 1.0 + ((t & 1) ? 1 : -1) * ((t + 1) / 2) * 0x1p-24 * (1 + t % 7);
    if (TryScaledPreimage(q, c, x)) return true;
  }
  for (int t = 1; t <= kTrials; ++t) {
    const double c = 1.0 + std::fmod(t * 0.6180339887498949, 1.0) * ((t & 1) ? 0.9 : -0.45);
    if (TryScaledPreimage(q, c, x)) return true;
  }
  return false;
}

template <size_t N>
void CopyOut(const dReal* from, std::array<double, N>& to) {
  std::memcpy(to.data(), from, sizeof(double) * N);
}

template <size_t N>
bool SameBits(const dReal* a, const std::array<double, N>& b) {
  return std::memcmp(a, b.data(), sizeof(double) * N) == 0;
}

// Sets the body's orientation to exactly the saved quaternion and matrix. ODE's getters return
// the body's own q and R (its documented internal data); where no preimage is found, or the
// saved R is not q's matrix (before a beamed body's first step), they are written there, and
// read back.
bool SetOrientationExactly(dBodyID body, const BodyState& saved) {
  const bool finite = std::all_of(saved.q_WB.begin(), saved.q_WB.end(), [](double v) { return std::isfinite(v); });
  dQuaternion x;
  if (finite && QuaternionPreimage(saved.q_WB, x)) dBodySetQuaternion(body, x);
  if (!SameBits(dBodyGetQuaternion(body), saved.q_WB) || !SameBits(dBodyGetRotation(body), saved.R_WB)) {
    std::memcpy(const_cast<dReal*>(dBodyGetQuaternion(body)), saved.q_WB.data(), sizeof(dQuaternion));
    std::memcpy(const_cast<dReal*>(dBodyGetRotation(body)), saved.R_WB.data(), sizeof(dMatrix3));
  }
  return SameBits(dBodyGetQuaternion(body), saved.q_WB) && SameBits(dBodyGetRotation(body), saved.R_WB);
}

const char* const kRestoreWhere = "World::RestoreState: ";

// One body, bit for bit, with its auto-disable countdown.
void SaveBody(dBodyID body, int steps_left, double time_left_s, BodyState& b) {
  CopyOut(dBodyGetPosition(body), b.p_W);
  CopyOut(dBodyGetQuaternion(body), b.q_WB);
  CopyOut(dBodyGetRotation(body), b.R_WB);
  CopyOut(dBodyGetLinearVel(body), b.v_W);
  CopyOut(dBodyGetAngularVel(body), b.w_W);
  CopyOut(dBodyGetForce(body), b.force_W);
  CopyOut(dBodyGetTorque(body), b.torque_W);
  b.enabled = dBodyIsEnabled(body) != 0;
  b.auto_disable_steps_left = steps_left;
  b.auto_disable_time_left_s = time_left_s;
}

// The body as saved; false if ODE did not keep its orientation.
bool WriteBody(dBodyID body, const BodyState& b) {
  if (!SetOrientationExactly(body, b)) return false;
  dBodySetPosition(body, b.p_W[0], b.p_W[1], b.p_W[2]);  // after R: the geoms follow
  dBodySetLinearVel(body, b.v_W[0], b.v_W[1], b.v_W[2]);
  dBodySetAngularVel(body, b.w_W[0], b.w_W[1], b.w_W[2]);
  dBodySetForce(body, b.force_W[0], b.force_W[1], b.force_W[2]);
  dBodySetTorque(body, b.torque_W[0], b.torque_W[1], b.torque_W[2]);
  if (b.enabled)
    dBodyEnable(body);
  else
    dBodyDisable(body);
  return true;
}

}  // namespace

void World::Beam(const BeamPose& pose) {
  Impl& m = *impl_;
  const RobotModel& robot = *model_;
  const std::vector<Eigen::Isometry3d> T_WL = BeamLinkPoses(robot, pose);
  for (size_t i = 0; i < robot.links.size(); ++i) {
    const Eigen::Vector3d p = T_WL[i] * robot.links[i].p_LC;
    dBodyID body = m.bodies[i];
    dBodySetPosition(body, p.x(), p.y(), p.z());
    dMatrix3 R;
    internal::ToOde(T_WL[i].linear(), R);
    dBodySetRotation(body, R);
    dBodySetLinearVel(body, 0, 0, 0);
    dBodySetAngularVel(body, 0, 0, 0);
    dBodySetForce(body, 0, 0, 0);
    dBodySetTorque(body, 0, 0, 0);
    m.EnableBody(i);
  }
  for (size_t i = 0; i < robot.actuated_joints.size() && !pose.keep_joint_commands; ++i) {
    dJointSetHingeParam(m.joints[robot.actuated_joints[i]], dParamVel, 0.0);
    m.target_angle[i] = i < pose.joint_angle_rad.size() ? pose.joint_angle_rad[i] : 0.0;
    m.target_velocity[i] = 0.0;
    m.velocity_command[i] = 0.0;
    m.velocity_in_flight[i] = 0.0;
  }
  m.extra_torso_force.setZero();
  m.contact_records.clear();
  if (m.rule && !pose.keep_joint_commands) m.rule->Reset();
  time_s_ = 0.0;
  step_count_ = 0;
  fallen_ = false;
  hash_ = kTrajectoryHashSeed;
  ReadSensors(config_.physics.step_s, true);  // also remembers these angles for the next rates
}

void World::SetSelfCollisionRuleActive(bool active) {
  Impl& m = *impl_;
  if (m.rule && !active) m.rule->Reset();
  m.rule_active = active;
}

bool World::joint_frozen(size_t actuated_joint) const { return impl_->rule && impl_->rule->frozen(actuated_joint); }

int World::self_collisions() const { return impl_->rule_pairs; }

bool World::ball_touched_robot() const { return impl_->ball_touched_robot; }

Eigen::AlignedBox2d World::robot_extent_xy() const {
  Eigen::AlignedBox2d box;
  for (dGeomID g : impl_->geoms) {
    dReal aabb[6];
    dGeomGetAABB(g, aabb);
    box.extend(Eigen::Vector2d(aabb[0], aabb[2]));
    box.extend(Eigen::Vector2d(aabb[1], aabb[3]));
  }
  return box;
}

void World::ShiftRobot(const Eigen::Vector3d& d) {
  Impl& m = *impl_;
  for (size_t i = 0; i < m.bodies.size(); ++i) {
    const dReal* p = dBodyGetPosition(m.bodies[i]);
    dBodySetPosition(m.bodies[i], p[0] + d.x(), p[1] + d.y(), p[2] + d.z());
    dBodySetLinearVel(m.bodies[i], 0, 0, 0);
    dBodySetAngularVel(m.bodies[i], 0, 0, 0);
    m.EnableBody(i);
  }
}

void World::Move(double x_m, double y_m, double yaw_rad, double torso_z_m) {
  BeamPose pose;
  pose.x_m = x_m;
  pose.y_m = y_m;
  pose.yaw_rad = yaw_rad;
  pose.torso_z_m = torso_z_m;
  joint_angles(&pose.joint_angle_rad);
  pose.keep_joint_commands = true;
  Beam(pose);
}

void World::SetBall(const Eigen::Vector3d& p_W, const Eigen::Vector3d& v_W) {
  Impl& m = *impl_;
  if (!m.ball) throw std::logic_error("World::SetBall: this world has no ball (its configuration's ball.enabled)");
  dBodySetPosition(m.ball, p_W.x(), p_W.y(), p_W.z());
  dBodySetLinearVel(m.ball, v_W.x(), v_W.y(), v_W.z());
  dBodySetAngularVel(m.ball, 0, 0, 0);
  dBodySetForce(m.ball, 0, 0, 0);
  dBodySetTorque(m.ball, 0, 0, 0);
  m.EnableBall();
}

bool World::has_ball() const { return impl_->ball != nullptr; }

BallState World::ball() const {
  const Impl& m = *impl_;
  BallState b;
  if (!m.ball) return b;
  b.p_W = Vec(dBodyGetPosition(m.ball));
  b.v_W = Vec(dBodyGetLinearVel(m.ball));
  b.w_W = Vec(dBodyGetAngularVel(m.ball));
  b.enabled = dBodyIsEnabled(m.ball) != 0;
  return b;
}

GroundTruth World::ground_truth() const {
  const Impl& m = *impl_;
  const RobotModel& robot = *model_;
  GroundTruth g;
  g.time_s = time_s_;
  auto link_pose = [&](int link) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = FromOde(dBodyGetRotation(m.bodies[link]));
    T.translation() = Vec(dBodyGetPosition(m.bodies[link])) - T.linear() * robot.links[link].p_LC;
    return T;
  };
  g.T_WT = link_pose(m.torso_link);
  g.v_WT = Vec(dBodyGetLinearVel(m.bodies[m.torso_link]));
  g.w_WT = Vec(dBodyGetAngularVel(m.bodies[m.torso_link]));
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < robot.links.size(); ++i)
    weighted += robot.links[i].mass_kg * Vec(dBodyGetPosition(m.bodies[i]));
  g.p_WCom = weighted / robot.total_mass_kg;
  for (int side = 0; side < 2; ++side) g.T_WF[side] = link_pose(m.foot_link[side]);
  return g;
}

Eigen::Isometry3d World::link_pose(int link) const {
  const Impl& m = *impl_;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = FromOde(dBodyGetRotation(m.bodies[link]));
  T.translation() = Vec(dBodyGetPosition(m.bodies[link])) - T.linear() * model_->links[link].p_LC;
  return T;
}

void World::joint_angles(std::vector<double>* angle_rad) const {
  const Impl& m = *impl_;
  angle_rad->resize(model_->actuated_joints.size());
  for (size_t i = 0; i < model_->actuated_joints.size(); ++i)
    (*angle_rad)[i] = dJointGetHingeAngle(m.joints[model_->actuated_joints[i]]);
}

SceneSnapshot World::Snapshot() const {
  const Impl& m = *impl_;
  const RobotModel& robot = *model_;
  SceneSnapshot scene;
  scene.time_s = time_s_;
  for (size_t i = 0; i < robot.links.size(); ++i) {
    const LinkSpec& link = robot.links[i];
    Eigen::Isometry3d T_WL = Eigen::Isometry3d::Identity();
    T_WL.linear() = FromOde(dBodyGetRotation(m.bodies[i]));
    T_WL.translation() = Vec(dBodyGetPosition(m.bodies[i])) - T_WL.linear() * link.p_LC;
    AppendLinkShapes(link, T_WL, &scene);
  }
  if (m.ball) {
    SceneShape ball;
    ball.kind = ShapeKind::kSphere;
    ball.size = {config_.ball.radius_m, 0.0, 0.0};
    const dReal* p = dBodyGetPosition(m.ball);
    const dReal* q = dBodyGetQuaternion(m.ball);
    ball.p_WS = {p[0], p[1], p[2]};
    ball.q_WS = {q[0], q[1], q[2], q[3]};
    ball.link_name = "ball";
    scene.shapes.push_back(ball);
  }
  SetSceneTorso(ground_truth().T_WT, &scene);
  return scene;
}

WorldState World::SaveState() const {
  const Impl& m = *impl_;
  WorldState s;
  s.origin = origin_;
  m.SaveOdeState(s);
  s.target_angle_rad = m.target_angle;
  s.target_velocity_radps = m.target_velocity;
  s.velocity_command_radps = m.velocity_command;
  s.velocity_in_flight_radps = m.velocity_in_flight;
  s.torso_force_W = m.extra_torso_force;
  s.sensors = sensor_state_;
  s.step_count = step_count_;
  s.fallen = fallen_;
  s.dead = dead_;
  s.trajectory_hash = hash_;
  s.ode_random_seed = dRandGetSeed();
  s.rule_active = m.rule_active;
  if (m.rule) {
    const SelfCollisionRule::State rule = m.rule->state();
    s.rule_step = rule.step;
    s.rule_frozen_at = rule.frozen_at;
  }
  return s;
}

void World::RestoreState(const WorldState& s) {
  Impl& m = *impl_;
  internal::CheckStateOrigin(*origin_, s.origin);
  if (m.ode_failed)
    throw std::runtime_error(std::string(kRestoreWhere) +
                             "this world died of an ODE error and cannot step again; restore into a new World");
  m.CheckStateShape(s);
  try {
    m.WriteOdeState(s);
  } catch (const internal::OdeFailure& failure) {
    throw std::runtime_error(kRestoreWhere + std::string(failure.message));
  }
  m.target_angle = s.target_angle_rad;
  m.target_velocity = s.target_velocity_radps;
  m.velocity_command = s.velocity_command_radps;
  m.velocity_in_flight = s.velocity_in_flight_radps;
  m.extra_torso_force = s.torso_force_W;
  m.contact_records.clear();
  sensor_state_ = s.sensors;
  m.rule_active = s.rule_active;
  if (m.rule) m.rule->set_state(SelfCollisionRule::State{s.rule_step, s.rule_frozen_at});
  step_count_ = s.step_count;
  time_s_ = static_cast<double>(step_count_) * config_.physics.step_s;
  fallen_ = s.fallen;
  dead_ = s.dead;
  hash_ = s.trajectory_hash;
}

// Bodies (bit for bit, with their auto-disable countdowns), the ball, the collision order and
// the hinge motors' velocities.
void World::Impl::SaveOdeState(WorldState& s) const {
  s.bodies.resize(bodies.size());
  for (size_t i = 0; i < bodies.size(); ++i) SaveBody(bodies[i], steps_left[i], time_left_s[i], s.bodies[i]);
  s.has_ball = ball != nullptr;
  if (ball) SaveBody(ball, ball_steps_left, ball_time_left_s, s.ball);
  // Collision order: a geom moved since the last collision goes to the front of its space, and
  // the contacts, so the solver's rows, follow this order.
  const int geom_count = dSpaceGetNumGeoms(robot_space);
  s.geom_order.resize(static_cast<size_t>(geom_count));
  for (int k = 0; k < geom_count; ++k)
    s.geom_order[k] = static_cast<int>(reinterpret_cast<intptr_t>(dGeomGetData(dSpaceGetGeom(robot_space, k))));
  s.motor_velocity_radps.resize(joints.size());
  for (size_t i = 0; i < joints.size(); ++i)
    s.motor_velocity_radps[i] =
        dJointGetType(joints[i]) == dJointTypeHinge ? dJointGetHingeParam(joints[i], dParamVel) : 0.0;
}

// Every per-body, per-joint and per-actuated-joint list of the state has this world's size, and
// geom_order is a permutation of its geoms.
void World::Impl::CheckStateShape(const WorldState& s) const {
  const std::string where = kRestoreWhere;
  const size_t n = target_angle.size();
  auto check_size = [&](const char* field, size_t got, size_t expected) {
    if (got != expected)
      throw std::invalid_argument(where + field + ": expected " + std::to_string(expected) + " entries, got " +
                                  std::to_string(got));
  };
  check_size("bodies", s.bodies.size(), bodies.size());
  if (s.has_ball != (ball != nullptr))
    throw std::invalid_argument(where + "has_ball: expected " + (ball ? "a ball" : "no ball") + ", got " +
                                (s.has_ball ? "one" : "none"));
  check_size("geom_order", s.geom_order.size(), geoms.size());
  check_size("motor_velocity_radps", s.motor_velocity_radps.size(), joints.size());
  check_size("target_angle_rad", s.target_angle_rad.size(), n);
  check_size("target_velocity_radps", s.target_velocity_radps.size(), n);
  check_size("velocity_command_radps", s.velocity_command_radps.size(), n);
  check_size("velocity_in_flight_radps", s.velocity_in_flight_radps.size(), n);
  check_size("rule_frozen_at", s.rule_frozen_at.size(), rule ? n : 0);
  check_size("sensors.previous_perceived_angle_rad", s.sensors.previous_perceived_angle_rad.size(), n);
  check_size("sensors.readings.joint_angle_rad", s.sensors.readings.joint_angle_rad.size(), n);
  check_size("sensors.readings.joint_rate_radps", s.sensors.readings.joint_rate_radps.size(), n);
  std::vector<bool> seen(geoms.size(), false);
  for (int g : s.geom_order) {
    if (g < 0 || static_cast<size_t>(g) >= geoms.size() || seen[g])
      throw std::invalid_argument(where + "geom_order: expected each geom index below " + std::to_string(geoms.size()) +
                                  " once, got " + std::to_string(g));
    seen[g] = true;
  }
}

// ODE's global dRand seed, the bodies, the collision order and the hinge motors, as saved.
void World::Impl::WriteOdeState(const WorldState& s) {
  dRandSetSeed(s.ode_random_seed);
  for (size_t i = 0; i < bodies.size(); ++i) {
    if (!WriteBody(bodies[i], s.bodies[i]))
      throw std::runtime_error(kRestoreWhere + std::string("body ") + std::to_string(i) +
                               ": ODE did not keep its orientation");
    steps_left[i] = s.bodies[i].auto_disable_steps_left;
    time_left_s[i] = s.bodies[i].auto_disable_time_left_s;
  }
  if (ball) {
    if (!WriteBody(ball, s.ball))
      throw std::runtime_error(kRestoreWhere + std::string("ball: ODE did not keep its orientation"));
    ball_steps_left = s.ball.auto_disable_steps_left;
    ball_time_left_s = s.ball.auto_disable_time_left_s;
  }
  // The saved collision order: each geom added goes to the front, so the last one first.
  for (dGeomID g : geoms) dSpaceRemove(robot_space, g);
  for (auto it = s.geom_order.rbegin(); it != s.geom_order.rend(); ++it) dSpaceAdd(robot_space, geoms[*it]);
  for (size_t i = 0; i < joints.size(); ++i)
    if (dJointGetType(joints[i]) == dJointTypeHinge)
      dJointSetHingeParam(joints[i], dParamVel, s.motor_velocity_radps[i]);
}

}  // namespace naowalk::sim
