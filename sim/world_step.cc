// One control period: the joint commands due now go to the motors, then per ODE step contacts
// (the ball's after the robot's), drag, the pending torso force, SimSpark's auto-disable and the
// step itself; after the last one the sensors, then the divergence check, the trajectory hash
// and the fall check.
#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/world_internal.h"

namespace naowalk::sim {
namespace {

using internal::Vec;

// ODE's auto-disable thresholds (dWorldCreate's defaults, stored squared as ODE stores them).
constexpr double kAutoDisableSpeedSq = 0.01 * 0.01;

}  // namespace

const char* ToString(StepStatus status) {
  switch (status) {
    case StepStatus::kOk: return "ok";
    case StepStatus::kFell: return "fell";
    case StepStatus::kNonFinite: return "non_finite";
    case StepStatus::kOdeError: return "ode_error";
    case StepStatus::kBadCommand: return "bad_command";
  }
  return "unknown";
}

void World::SetJointTargets(const std::vector<double>& angle_rad, const std::vector<double>& velocity_radps) {
  Impl& m = *impl_;
  const size_t n = std::min(angle_rad.size(), m.target_angle.size());
  for (size_t i = 0; i < n; ++i) m.target_angle[i] = angle_rad[i];
  for (size_t i = 0; i < m.target_velocity.size(); ++i)
    m.target_velocity[i] = i < velocity_radps.size() ? velocity_radps[i] : 0.0;
}

void World::SetJointVelocityCommands(const std::vector<double>& velocity_radps) {
  Impl& m = *impl_;
  const size_t n = std::min(velocity_radps.size(), m.velocity_command.size());
  for (size_t i = 0; i < n; ++i) m.velocity_command[i] = velocity_radps[i];
}

void World::ApplyTorsoForce(const Eigen::Vector3d& force_W) { impl_->extra_torso_force = force_W; }

void World::StepPhysicsOnly(bool with_contacts) {
  Impl& m = *impl_;
  if (dead_) return;
  try {
    m.record_contacts = false;
    if (with_contacts) {
      dSpaceCollide2(reinterpret_cast<dGeomID>(m.robot_space), m.ground, &m, &Impl::NearCallback);
      m.CollideBall();
    }
    m.AutoDisable(config_.physics.step_s);
    dWorldStep(m.world, config_.physics.step_s);
    dJointGroupEmpty(m.contacts);
  } catch (const internal::OdeFailure&) {
    dead_ = true;
    m.ode_failed = true;
  }
}

StepStatus World::Step() {
  Impl& m = *impl_;
  if (dead_) return StepStatus::kNonFinite;
  const StepStatus command_status = m.SendMotorCommands(*model_, config_);
  if (!StepPhysics()) return StepStatus::kOdeError;
  m.extra_torso_force.setZero();
  ++step_count_;
  time_s_ = static_cast<double>(step_count_) * config_.physics.step_s;
  if (m.rule && m.rule_active) {
    // The server's rules run after its physics step; a freeze acts on the next step's motors.
    const std::vector<int>& links = m.rule->links();
    for (size_t k = 0; k < links.size(); ++k) m.rule_poses[k] = link_pose(links[k]);
    m.rule_pairs = m.rule->Update(m.rule_poses);
  }

  internal::BodyStateHash bodies = internal::HashBodyStates(hash_, m.bodies);
  if (m.ball) bodies = internal::HashBodyState(bodies, m.ball);
  hash_ = bodies.hash;
  if (bodies.diverged) {
    dead_ = true;
    return StepStatus::kNonFinite;
  }
  if (m.TorsoFallen(config_.fall)) fallen_ = true;
  return fallen_ ? StepStatus::kFell : command_status;
}

// The period's ODE steps; the sensors read the last one before its contact joints go. False,
// and the world dead, if ODE reported an error.
bool World::StepPhysics() {
  Impl& m = *impl_;
  const PhysicsConfig& p = config_.physics;
  const double dt = p.step_s / p.substeps;
  try {
    for (int sub = 0; sub < p.substeps; ++sub) {
      const bool last = sub + 1 == p.substeps;
      m.CollideAll(last);
      m.ApplyDragAndTorsoForce();
      m.StepOde(dt);
      if (last) ReadSensors(static_cast<double>(step_count_ + 1) * p.step_s, false);
      dJointGroupEmpty(m.contacts);
    }
  } catch (const internal::OdeFailure&) {
    dead_ = true;
    m.ode_failed = true;
    dJointGroupEmpty(m.contacts);
    return false;
  }
  return true;
}

// What the sensors sense, from the bodies, joints and this step's contact feedback; then the
// sensor model (sim/sensor_model.h).
void World::ReadSensors(double time_s, bool after_beam) {
  Impl& m = *impl_;
  const RobotModel& robot = *model_;
  SensedState& sensed = m.sensed;
  sensed.time_s = time_s;
  for (size_t i = 0; i < robot.actuated_joints.size(); ++i) {
    dJointID j = m.joints[robot.actuated_joints[i]];
    sensed.joint_angle_rad[i] = dJointGetHingeAngle(j);
    sensed.joint_rate_radps[i] = dJointGetHingeAngleRate(j);
  }
  dBodyID torso = m.bodies[m.torso_link];
  sensed.R_WT = internal::FromOde(dBodyGetRotation(torso));
  sensed.w_WT = Vec(dBodyGetAngularVel(torso));
  sensed.v_WT = Vec(dBodyGetLinearVel(torso));
  for (int side = 0; side < 2; ++side) {
    const int link = m.foot_link[side];
    dBodyID foot = m.bodies[link];
    sensed.R_WF[side] = internal::FromOde(dBodyGetRotation(foot));
    sensed.p_WF[side] = Vec(dBodyGetPosition(foot)) - sensed.R_WF[side] * robot.links[link].p_LC;
    sensed.p_FC[side] = robot.links[link].p_LC;
  }
  sensed.contacts.clear();
  for (const auto& record : m.contact_records)
    sensed.contacts.push_back({record.foot, record.p_W, Vec(record.feedback->f1)});
  if (after_beam) {
    PerceiveAfterBeam(sensor_settings_, sensed, sensor_state_);
  } else {
    Perceive(sensor_settings_, sensed, sensor_state_);
  }
}

void World::Impl::EnableBody(size_t link) {
  dBodyEnable(bodies[link]);
  steps_left[link] = idle_steps;
  time_left_s[link] = idle_time_s;
}

void World::Impl::EnableBall() {
  dBodyEnable(ball);
  ball_steps_left = idle_steps;
  ball_time_left_s = idle_time_s;
}

// One velocity per joint for the whole period. SimSpark timing applies what the controller sent
// one cycle ago; ideal timing servos toward the target from the true angle now.
StepStatus World::Impl::SendMotorCommands(const RobotModel& robot, const WorldConfig& config) {
  StepStatus status = StepStatus::kOk;
  const bool simspark = config.timing == Timing::kSimSpark;
  for (size_t i = 0; i < robot.actuated_joints.size(); ++i) {
    const int joint_index = robot.actuated_joints[i];
    const JointSpec& joint = robot.joints[joint_index];
    dJointID j = joints[joint_index];
    const double q = dJointGetHingeAngle(j);
    double v;
    if (simspark) {
      v = velocity_in_flight[i];
      if (std::isfinite(velocity_command[i])) {
        velocity_in_flight[i] = velocity_command[i];
      } else {
        status = StepStatus::kBadCommand;  // the joint keeps its previous command
      }
    } else {
      const double qd = dJointGetHingeAngleRate(j);
      v = target_velocity[i] + config.servo.kp_per_s * (target_angle[i] - q) +
          config.servo.kd * (target_velocity[i] - qd);
      if (!std::isfinite(v)) {
        status = StepStatus::kBadCommand;
        continue;
      }
    }
    v = std::clamp(v, -joint.velocity_limit_radps, joint.velocity_limit_radps);
    if (simspark) v = static_cast<float>(v);  // a hinge effector's value is a float
    if (rule && rule->frozen(i)) v = 0.0;     // the self-collision rule's freeze (hingeeffector.cpp)
    const bool inside = joint.type == JointType::kContinuous || (q > joint.lower_rad && q < joint.upper_rad);
    if (config.servo.gate_at_limits && !inside) continue;
    dJointSetHingeParam(j, dParamVel, v);
    if (v != 0.0) EnableBody(static_cast<size_t>(joint.child_link));
  }
  return status;
}

void World::Impl::CollideAll(bool record) {
  record_contacts = record;
  feedback_used = 0;
  contact_records.clear();
  if (record) ball_touched_robot = false;
  dSpaceCollide2(reinterpret_cast<dGeomID>(robot_space), ground, this, &Impl::NearCallback);
  if (physics->self_collision) dSpaceCollide(robot_space, this, &Impl::NearCallback);
  CollideBall();
}

void World::Impl::CollideBall() {
  if (!ball) return;
  CollideBallWith(ground, ball_ground_surface);
  dSpaceCollide2(reinterpret_cast<dGeomID>(robot_space), ball_geom, this, &Impl::BallNearCallback);
}

void World::Impl::ApplyDragAndTorsoForce() {
  const PhysicsConfig& p = *physics;
  for (dBodyID body : bodies) {
    const dReal* v = dBodyGetLinearVel(body);
    const dReal* w = dBodyGetAngularVel(body);
    dBodyAddForce(body, -p.linear_drag * v[0], -p.linear_drag * v[1], -p.linear_drag * v[2]);
    dBodyAddTorque(body, -p.angular_drag * w[0], -p.angular_drag * w[1], -p.angular_drag * w[2]);
  }
  if (ball) {
    const BallConfig& b = *ball_config;
    const dReal* v = dBodyGetLinearVel(ball);
    const dReal* w = dBodyGetAngularVel(ball);
    dBodyAddForce(ball, -b.linear_drag * v[0], -b.linear_drag * v[1], -b.linear_drag * v[2]);
    dBodyAddTorque(ball, -b.angular_drag * w[0], -b.angular_drag * w[1], -b.angular_drag * w[2]);
  }
  if (extra_torso_force.squaredNorm() > 0) {
    EnableBody(static_cast<size_t>(torso_link));
    dBodyAddForce(bodies[torso_link], extra_torso_force.x(), extra_torso_force.y(), extra_torso_force.z());
  }
}

void World::Impl::StepOde(double dt) {
  AutoDisable(dt);
  if (physics->stepper == Stepper::kWorldStep) {
    dWorldStep(world, dt);
  } else {
    dWorldQuickStep(world, dt);
  }
}

void World::Impl::AutoDisable(double dt) {
  if (!auto_disable) return;
  for (size_t i = 0; i < bodies.size(); ++i) AutoDisableBody(bodies[i], steps_left[i], time_left_s[i], dt);
  if (ball) AutoDisableBody(ball, ball_steps_left, ball_time_left_s, dt);
}

void World::Impl::AutoDisableBody(dBodyID body, int& steps, double& time_s, double dt) const {
  if (dBodyGetNumJoints(body) == 0 || !dBodyIsEnabled(body)) return;  // ODE: not in mid-air
  const dReal* v = dBodyGetLinearVel(body);
  const dReal* w = dBodyGetAngularVel(body);
  const bool idle = !(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] > kAutoDisableSpeedSq) &&
                    !(w[0] * w[0] + w[1] * w[1] + w[2] * w[2] > kAutoDisableSpeedSq);
  if (idle) {
    --steps;
    time_s -= dt;
  } else {
    steps = idle_steps;
    time_s = idle_time_s;
  }
  if (steps <= 0 && time_s <= 0) {
    dBodyDisable(body);
    dBodySetLinearVel(body, 0, 0, 0);
    dBodySetAngularVel(body, 0, 0, 0);
  }
}

void World::Impl::NearCallback(void* data, dGeomID a, dGeomID b) { static_cast<Impl*>(data)->Collide(a, b); }

void World::Impl::Collide(dGeomID a, dGeomID b) {
  dBodyID body_a = dGeomGetBody(a), body_b = dGeomGetBody(b);
  if (body_a && body_b && dAreConnectedExcluding(body_a, body_b, dJointTypeContact)) return;
  dContact contact[64];
  const int max_contacts = std::min(physics->max_contacts_per_pair, 64);
  const int n = dCollide(a, b, max_contacts, &contact[0].geom, sizeof(dContact));
  for (int i = 0; i < n; ++i) {
    contact[i].surface = surface;
    dJointID j = dJointCreateContact(world, contacts, &contact[i]);
    dJointAttach(j, body_a, body_b);
    if (!record_contacts) continue;
    const int link_a = body_a ? static_cast<int>(reinterpret_cast<intptr_t>(dBodyGetData(body_a))) : -1;
    const int link_b = body_b ? static_cast<int>(reinterpret_cast<intptr_t>(dBodyGetData(body_b))) : -1;
    // Only robot-ground contacts count for the foot sensors here; body1 is then the robot link.
    if (link_b >= 0 || link_a < 0) continue;
    RecordFootContact(link_a, j, contact[i].geom.pos);
  }
}

void World::Impl::RecordFootContact(int link, dJointID j, const dReal* p_W) {
  const int foot = foot_of_link[static_cast<size_t>(link)];
  if (foot < 0 || feedback_used >= feedback_pool.size()) return;
  dJointFeedback* fb = &feedback_pool[feedback_used++];
  *fb = dJointFeedback{};  // a contact of a disabled body gets no forces: it reads zero
  dJointSetFeedback(j, fb);
  contact_records.push_back({foot, Vec(p_W), fb});
}

void World::Impl::BallNearCallback(void* data, dGeomID a, dGeomID b) {
  Impl& m = *static_cast<Impl*>(data);
  m.CollideBallWith(a == m.ball_geom ? b : a, m.ball_robot_surface);
}

// Each contact joint is attached in dCollide's order: the ball and the ground, or the robot's
// link and the ball. As SimSpark's foot perceptors do, a foot's contacts with the ball count in
// its FRP.
void World::Impl::CollideBallWith(dGeomID other, const dSurfaceParameters& ball_surface) {
  dBodyID link_body = dGeomGetBody(other);  // null for the ground
  dContact contact[64];
  const int max_contacts = std::min(physics->max_contacts_per_pair, 64);
  const int n = link_body ? dCollide(other, ball_geom, max_contacts, &contact[0].geom, sizeof(dContact))
                          : dCollide(ball_geom, other, max_contacts, &contact[0].geom, sizeof(dContact));
  for (int i = 0; i < n; ++i) {
    contact[i].surface = ball_surface;
    dJointID j = dJointCreateContact(world, contacts, &contact[i]);
    if (!link_body) {
      dJointAttach(j, ball, nullptr);
      continue;
    }
    dJointAttach(j, link_body, ball);
    if (record_contacts) ball_touched_robot = true;
    if (record_contacts)
      RecordFootContact(static_cast<int>(reinterpret_cast<intptr_t>(dBodyGetData(link_body))), j, contact[i].geom.pos);
  }
}

// Torso below the fall height or tilted past the fall limit.
bool World::Impl::TorsoFallen(const FallConfig& fall) const {
  const dReal* p = dBodyGetPosition(bodies[torso_link]);
  const dReal* R = dBodyGetRotation(bodies[torso_link]);
  return p[2] < fall.min_torso_height_m || R[10] < fall.min_torso_up_z;
}

}  // namespace naowalk::sim
