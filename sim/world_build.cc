// Building a World: the ODE world and its spaces with SimSpark's settings, one body per link
// with its collision geoms, one joint per model joint, all at the model's zero pose, and the
// ball if the configuration has one; then the robot is beamed to the default pose.
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/world_internal.h"

namespace naowalk::sim {

using internal::OdeFailure;

World::World(std::shared_ptr<const RobotModel> model, const WorldConfig& config, uint64_t seed)
    : model_(std::move(model)), config_(config), impl_(std::make_unique<Impl>()) {
  if (!model_) throw ModelError("world: expected a robot model, got none");
  ValidateWorldConfig(config_, "world config");
  const RobotModel& robot = *model_;
  Impl& m = *impl_;
  m.FindTorsoAndFeet(robot, config_.sensors);  // before any ODE object exists: nothing to free
  internal::InitOdeOnce();
  m.physics = &config_.physics;
  m.ball_config = &config_.ball;
  sensor_settings_ = SensorModelSettingsOf(config_);
  const std::vector<Eigen::Isometry3d> T_root_L = robot.LinkPosesInRoot({});
  try {
    m.CreateWorldAndSpaces(config_.physics);
    m.CreateBodiesAndGeoms(robot, T_root_L);
    m.CreateJoints(robot, T_root_L, config_.physics);
    if (config_.ball.enabled) m.CreateBall(config_.ball);
  } catch (const OdeFailure& failure) {
    throw std::runtime_error(std::string("world: ") + failure.message);
  }
  m.AllocateStepBuffers(robot, config_.physics);
  if (config_.self_collision_rule.enabled) {
    m.rule = std::make_unique<SelfCollisionRule>(robot, config_.self_collision_rule, config_.physics.step_s);
    m.rule_poses.resize(m.rule->links().size());
  }
  sensor_state_ = InitialSensorState(robot.actuated_joints.size(), seed);
  origin_ = internal::MakeStateOrigin(robot, config_);
  Beam(BeamPose{});
}

World::~World() {
  Impl& m = *impl_;
  if (m.contacts) dJointGroupDestroy(m.contacts);
  if (m.robot_space) dSpaceDestroy(m.robot_space);
  if (m.space) dSpaceDestroy(m.space);
  if (m.world) dWorldDestroy(m.world);
  if (m.threading && m.ode_failed)
    internal::KeepUntilExit(m.threading);
  else if (m.threading)
    dThreadingFreeImplementation(m.threading);
}

// The torso and the feet the sensors read (a foot is its link plus every link below it, e.g. a
// toe).
void World::Impl::FindTorsoAndFeet(const RobotModel& robot, const SensorConfig& sensors) {
  auto find = [&](const std::string& name, const std::string& key) {
    const int link = robot.FindLink(name);
    if (link < 0)
      throw ModelError(robot.source + ": expected a link \"" + name + "\" (the world configuration's " + key +
                       "), got no link of that name");
    return link;
  };
  torso_link = find(sensors.torso_link, "sensors.torso_link");
  foot_of_link.assign(robot.links.size(), -1);
  for (int side = 0; side < 2; ++side) {
    const int foot = find(sensors.foot_links[side], "sensors.foot_links[" + std::to_string(side) + "]");
    foot_link[side] = foot;
    foot_of_link[foot] = side;
    for (const JointSpec& joint : robot.joints)  // tree order: parents come first
      if (foot_of_link[joint.parent_link] == side) foot_of_link[joint.child_link] = side;
  }
}

// The world with SimSpark's settings (auto-disable is done by AutoDisable, not by ODE), its
// single-threaded threading object, the ground plane's space, the robot's space and the contact
// surface.
void World::Impl::CreateWorldAndSpaces(const PhysicsConfig& p) {
  world = dWorldCreate();
  dWorldSetGravity(world, 0, 0, p.gravity_mps2);
  dWorldSetCFM(world, p.world_cfm);
  dWorldSetERP(world, p.world_erp);
  dWorldSetAutoDisableFlag(world, 0);
  auto_disable = p.auto_disable;
  idle_steps = dWorldGetAutoDisableSteps(world);
  idle_time_s = dWorldGetAutoDisableTime(world);
  dWorldSetContactSurfaceLayer(world, p.contact_surface_layer_m);
  dWorldSetQuickStepNumIterations(world, p.quickstep_iterations);
  threading = dThreadingAllocateSelfThreadedImplementation();
  dWorldSetStepThreadingImplementation(world, dThreadingImplementationGetFunctions(threading), threading);
  space = dHashSpaceCreate(nullptr);
  robot_space = dHashSpaceCreate(nullptr);
  dSpaceSetCleanup(robot_space, 1);
  ground = dCreatePlane(space, 0, 0, 1, 0);
  contacts = dJointGroupCreate(0);

  surface.mode = dContactSoftERP | dContactSoftCFM | dContactSlip1 | dContactSlip2;
  surface.mu = std::isinf(p.contact_mu) ? dInfinity : p.contact_mu;
  surface.soft_erp = p.contact_soft_erp;
  surface.soft_cfm = p.contact_soft_cfm;
  surface.slip1 = p.contact_slip;
  surface.slip2 = p.contact_slip;
}

// Bodies at the zero pose, each placed at its centre of mass, with their collision geoms.
void World::Impl::CreateBodiesAndGeoms(const RobotModel& robot, const std::vector<Eigen::Isometry3d>& T_root_L) {
  for (size_t i = 0; i < robot.links.size(); ++i) {
    const LinkSpec& link = robot.links[i];
    dBodyID body = dBodyCreate(world);
    dBodySetData(body, reinterpret_cast<void*>(static_cast<intptr_t>(i)));
    dMass mass;
    dMassSetParameters(&mass, link.mass_kg, 0, 0, 0, link.I_C(0, 0), link.I_C(1, 1), link.I_C(2, 2), link.I_C(0, 1),
                       link.I_C(0, 2), link.I_C(1, 2));
    dBodySetMass(body, &mass);
    const Eigen::Vector3d p_com = T_root_L[i] * link.p_LC;
    dBodySetPosition(body, p_com.x(), p_com.y(), p_com.z());
    dMatrix3 R;
    internal::ToOde(T_root_L[i].linear(), R);
    dBodySetRotation(body, R);
    for (const CollisionShape& shape : link.collisions) {
      dGeomID g = nullptr;
      switch (shape.kind) {
        case ShapeKind::kBox: g = dCreateBox(robot_space, shape.size.x(), shape.size.y(), shape.size.z()); break;
        case ShapeKind::kSphere: g = dCreateSphere(robot_space, shape.size.x()); break;
        case ShapeKind::kCapsule: g = dCreateCapsule(robot_space, shape.size.x(), shape.size.y()); break;
        case ShapeKind::kCylinder: g = dCreateCylinder(robot_space, shape.size.x(), shape.size.y()); break;
      }
      dGeomSetBody(g, body);
      dGeomSetData(g, reinterpret_cast<void*>(static_cast<intptr_t>(geoms.size())));
      geoms.push_back(g);
      const Eigen::Vector3d offset = shape.T_LS.translation() - link.p_LC;
      dGeomSetOffsetPosition(g, offset.x(), offset.y(), offset.z());
      dMatrix3 Rs;
      internal::ToOde(shape.T_LS.linear(), Rs);
      dGeomSetOffsetRotation(g, Rs);
    }
    bodies.push_back(body);
  }
}

// Joints: body1 = child, body2 = parent, as SimSpark attaches them; hinges with SimSpark's stop
// and motor parameters, at rest.
void World::Impl::CreateJoints(const RobotModel& robot, const std::vector<Eigen::Isometry3d>& T_root_L,
                               const PhysicsConfig& p) {
  for (const JointSpec& joint : robot.joints) {
    const Eigen::Isometry3d T_root_J = T_root_L[joint.parent_link] * joint.T_PJ;
    dBodyID child = bodies[joint.child_link], parent = bodies[joint.parent_link];
    dJointID j = nullptr;
    if (joint.type == JointType::kFixed) {
      j = dJointCreateFixed(world, nullptr);
      dJointAttach(j, child, parent);
      dJointSetFixed(j);
    } else {
      j = dJointCreateHinge(world, nullptr);
      dJointAttach(j, child, parent);
      const Eigen::Vector3d anchor = T_root_J.translation();
      const Eigen::Vector3d axis = T_root_J.linear() * joint.axis_J;
      dJointSetHingeAnchor(j, anchor.x(), anchor.y(), anchor.z());
      dJointSetHingeAxis(j, axis.x(), axis.y(), axis.z());
      if (joint.type == JointType::kRevolute) {
        dJointSetHingeParam(j, dParamLoStop, joint.lower_rad);
        dJointSetHingeParam(j, dParamHiStop, joint.upper_rad);
      }
      dJointSetHingeParam(j, dParamStopERP, p.joint_stop_erp);
      dJointSetHingeParam(j, dParamStopCFM, p.joint_stop_cfm);
      dJointSetHingeParam(j, dParamCFM, p.joint_cfm);
      dJointSetHingeParam(j, dParamFudgeFactor, p.joint_fudge_factor);
      dJointSetHingeParam(j, dParamBounce, p.joint_bounce);
      dJointSetHingeParam(j, dParamFMax, joint.effort_limit_nm);
      dJointSetHingeParam(j, dParamVel, 0.0);
    }
    joints.push_back(j);
  }
}

// The ball's body (a solid sphere), after the robot's: SimSpark's ball.rsg at rest at
// (0, 0, radius). Its contact surfaces: bounce, soft ERP and CFM, force-dependent slip.
void World::Impl::CreateBall(const BallConfig& b) {
  ball = dBodyCreate(world);
  dBodySetData(ball, reinterpret_cast<void*>(static_cast<intptr_t>(-1)));  // no link
  dMass mass;
  dMassSetSphereTotal(&mass, b.mass_kg, b.radius_m);
  dBodySetMass(ball, &mass);
  dBodySetPosition(ball, 0, 0, b.radius_m);
  ball_geom = dCreateSphere(space, b.radius_m);
  dGeomSetBody(ball_geom, ball);
  auto surface_of = [](const BallContactConfig& c) {
    dSurfaceParameters s{};
    s.mode = dContactBounce | dContactSoftERP | dContactSoftCFM | dContactSlip1 | dContactSlip2;
    s.mu = std::isinf(c.mu) ? dInfinity : c.mu;
    s.bounce = c.bounce;
    s.bounce_vel = c.bounce_min_speed_mps;
    s.soft_erp = c.soft_erp;
    s.soft_cfm = c.soft_cfm;
    s.slip1 = c.slip;
    s.slip2 = c.slip;
    return s;
  };
  ball_ground_surface = surface_of(b.ground);
  ball_robot_surface = surface_of(b.robot);
  ball_steps_left = idle_steps;
  ball_time_left_s = idle_time_s;
}

// Everything Step() fills, sized once here so that it never allocates: the contact feedback
// pool, the commands, the auto-disable countdowns and the sensed state.
void World::Impl::AllocateStepBuffers(const RobotModel& robot, const PhysicsConfig& p) {
  const size_t max_contacts = robot.links.size() * 8 * static_cast<size_t>(p.max_contacts_per_pair);
  feedback_pool.resize(max_contacts);
  contact_records.reserve(max_contacts);
  const size_t n = robot.actuated_joints.size();
  target_angle.assign(n, 0.0);
  target_velocity.assign(n, 0.0);
  velocity_command.assign(n, 0.0);
  velocity_in_flight.assign(n, 0.0);
  steps_left.assign(robot.links.size(), idle_steps);
  time_left_s.assign(robot.links.size(), idle_time_s);
  sensed.joint_angle_rad.assign(n, 0.0);
  sensed.joint_rate_radps.assign(n, 0.0);
  sensed.contacts.reserve(max_contacts);
  sensed.has_foot = {true, true};  // FindTorsoAndFeet found both
}

}  // namespace naowalk::sim
