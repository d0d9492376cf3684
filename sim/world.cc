#include "sim/world.h"

#include <ode/ode.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <string>
#include <vector>

#include "sim/scene_from_pose.h"
#include "sim/splitmix64.h"

namespace naowalk::sim {
namespace {

// ODE calls these on internal errors and failed assertions; by default it aborts the process.
// Throwing turns the failure into a ModelError at construction and kOdeError in Step().
struct OdeFailure {
  char message[256];
};

[[noreturn]] void ThrowOdeFailure(int errnum, const char* msg, va_list ap) {
  OdeFailure failure{};
  int n = std::snprintf(failure.message, sizeof(failure.message), "ODE error %d: ", errnum);
  if (n < 0) n = 0;
  std::vsnprintf(failure.message + n, sizeof(failure.message) - static_cast<size_t>(n), msg, ap);
  throw failure;
}

// An ODE failure thrown out of a threaded step leaves that step's jobs in the threading
// object's job list, and freeing it then fails an ODE assertion inside a destructor (which
// would terminate the process). Such objects are kept, reachable, until the process exits:
// a few hundred bytes per world that died of an ODE error.
void KeepUntilExit(dThreadingImplementationID threading) {
  static std::mutex mutex;
  static auto* kept = new std::vector<dThreadingImplementationID>();
  const std::lock_guard<std::mutex> lock(mutex);
  kept->push_back(threading);
}

thread_local int ode_warning_count = 0;
void CountOdeMessage(int, const char*, va_list) { ++ode_warning_count; }

void InitOdeOnce() {
  static std::once_flag once;
  std::call_once(once, [] {
    dInitODE2(0);
    dSetErrorHandler(&ThrowOdeFailure);
    dSetDebugHandler(&ThrowOdeFailure);
    dSetMessageHandler(&CountOdeMessage);
  });
  thread_local bool thread_ready = false;
  if (!thread_ready) {
    dAllocateODEDataForThread(dAllocateMaskAll);
    thread_ready = true;
  }
}

void ToOde(const Eigen::Matrix3d& R, dMatrix3 out) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out[r * 4 + c] = R(r, c);
    out[r * 4 + 3] = 0;
  }
}

Eigen::Matrix3d FromOde(const dReal* R) {
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = R[r * 4 + c];
  return m;
}

Eigen::Vector3d Vec(const dReal* v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

// splitmix64 for seeding, then a 64-bit xorshift* stream with Box-Muller normals: the same
// numbers on every platform and standard library.
class NoiseSource {
 public:
  explicit NoiseSource(uint64_t seed) {
    state_ = SplitMix64(seed) | 1ull;
  }
  double Normal(double sigma) {
    if (sigma <= 0) return 0.0;
    const double u1 = (static_cast<double>(Next() >> 11) + 1.0) * 0x1.0p-53;
    const double u2 = static_cast<double>(Next() >> 11) * 0x1.0p-53;
    return sigma * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }

 private:
  uint64_t Next() {
    state_ ^= state_ >> 12;
    state_ ^= state_ << 25;
    state_ ^= state_ >> 27;
    return state_ * 0x2545F4914F6CDD1Dull;
  }
  uint64_t state_;
};

double Quantize(double value, double scale, bool enabled) {
  if (!enabled) return value;
  // SimSpark prints 2 decimals of the value in its own unit (value * scale).
  return std::round(value * scale * 100.0) / 100.0 / scale;
}

constexpr double kRadToDeg = 180.0 / M_PI;
constexpr uint64_t kHashSeed = 0xcbf29ce484222325ull;
constexpr double kDivergedSpeed = 1e4;  // m/s or rad/s: anything faster is a blown-up world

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

struct World::Impl {
  dWorldID world = nullptr;
  dSpaceID space = nullptr;        // top-level space: the ground plane
  dSpaceID robot_space = nullptr;  // the robot's geoms
  dGeomID ground = nullptr;
  dJointGroupID contacts = nullptr;
  dThreadingImplementationID threading = nullptr;
  bool ode_failed = false;  // ODE raised an error inside a step (see ~World)

  std::vector<dBodyID> bodies;                 // per link
  std::vector<dJointID> joints;                // per model joint
  // Ideal timing: the in-world servo's targets. SimSpark timing: the velocities received this
  // cycle (velocity_command) and those received one cycle earlier, which act in this step.
  std::vector<double> target_angle, target_velocity, velocity_command, velocity_in_flight;
  std::vector<double> previous_perceived_angle;  // SimSpark timing: for the joint rates
  Eigen::Vector3d accel_before_step_T = Eigen::Vector3d::Zero();  // SimSpark's stale ACC
  Eigen::Vector3d extra_torso_force = Eigen::Vector3d::Zero();
  int torso_link = 0;
  std::array<int, 2> foot_link{-1, -1};
  std::vector<int> foot_of_link;               // per link: 0 left, 1 right, -1 none

  struct ContactRecord {
    int foot;
    Eigen::Vector3d p_W;
    dJointFeedback* feedback;
  };
  std::vector<dJointFeedback> feedback_pool;
  std::vector<ContactRecord> contact_records;
  size_t feedback_used = 0;
  bool record_contacts = false;

  Eigen::Vector3d previous_torso_velocity = Eigen::Vector3d::Zero();
  NoiseSource noise{0};

  const PhysicsConfig* physics = nullptr;
  dSurfaceParameters surface{};

  static void NearCallback(void* data, dGeomID a, dGeomID b) {
    static_cast<Impl*>(data)->Collide(a, b);
  }

  void Collide(dGeomID a, dGeomID b) {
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
      // Only robot-ground contacts count for the foot sensors; body1 is then the robot link.
      if (link_b >= 0 || link_a < 0) continue;
      const int foot = foot_of_link[link_a];
      if (foot < 0 || feedback_used >= feedback_pool.size()) continue;
      dJointFeedback* fb = &feedback_pool[feedback_used++];
      *fb = dJointFeedback{};  // a contact of a disabled body gets no forces: it reads zero
      dJointSetFeedback(j, fb);
      contact_records.push_back({foot, Vec(contact[i].geom.pos), fb});
    }
  }
};

World::World(std::shared_ptr<const RobotModel> model, const WorldConfig& config, uint64_t seed)
    : model_(std::move(model)), config_(config), impl_(std::make_unique<Impl>()) {
  if (!model_) throw ModelError("world: expected a robot model, got none");
  ValidateWorldConfig(config_, "world config");
  InitOdeOnce();
  Impl& m = *impl_;
  m.physics = &config_.physics;
  m.noise = NoiseSource(seed);
  const RobotModel& robot = *model_;
  const PhysicsConfig& p = config_.physics;
  try {
    m.world = dWorldCreate();
    dWorldSetGravity(m.world, 0, 0, p.gravity_mps2);
    dWorldSetCFM(m.world, p.world_cfm);
    dWorldSetERP(m.world, p.world_erp);
    dWorldSetAutoDisableFlag(m.world, p.auto_disable ? 1 : 0);
    dWorldSetContactSurfaceLayer(m.world, p.contact_surface_layer_m);
    dWorldSetQuickStepNumIterations(m.world, p.quickstep_iterations);
    m.threading = dThreadingAllocateSelfThreadedImplementation();
    dWorldSetStepThreadingImplementation(m.world, dThreadingImplementationGetFunctions(m.threading),
                                         m.threading);
    m.space = dHashSpaceCreate(nullptr);
    m.robot_space = dHashSpaceCreate(nullptr);
    dSpaceSetCleanup(m.robot_space, 1);
    m.ground = dCreatePlane(m.space, 0, 0, 1, 0);
    m.contacts = dJointGroupCreate(0);

    m.surface.mode = dContactSoftERP | dContactSoftCFM | dContactSlip1 | dContactSlip2;
    m.surface.mu = std::isinf(p.contact_mu) ? dInfinity : p.contact_mu;
    m.surface.soft_erp = p.contact_soft_erp;
    m.surface.soft_cfm = p.contact_soft_cfm;
    m.surface.slip1 = p.contact_slip;
    m.surface.slip2 = p.contact_slip;

    // Bodies at the zero pose, each placed at its centre of mass.
    const auto T_root_L = robot.LinkPosesInRoot({});
    size_t geom_count = 0;
    for (size_t i = 0; i < robot.links.size(); ++i) {
      const LinkSpec& link = robot.links[i];
      dBodyID body = dBodyCreate(m.world);
      dBodySetData(body, reinterpret_cast<void*>(static_cast<intptr_t>(i)));
      dMass mass;
      dMassSetParameters(&mass, link.mass_kg, 0, 0, 0, link.I_C(0, 0), link.I_C(1, 1), link.I_C(2, 2),
                         link.I_C(0, 1), link.I_C(0, 2), link.I_C(1, 2));
      dBodySetMass(body, &mass);
      const Eigen::Vector3d p_com = T_root_L[i] * link.p_LC;
      dBodySetPosition(body, p_com.x(), p_com.y(), p_com.z());
      dMatrix3 R;
      ToOde(T_root_L[i].linear(), R);
      dBodySetRotation(body, R);
      for (const CollisionShape& shape : link.collisions) {
        dGeomID g = nullptr;
        switch (shape.kind) {
          case ShapeKind::kBox: g = dCreateBox(m.robot_space, shape.size.x(), shape.size.y(), shape.size.z()); break;
          case ShapeKind::kSphere: g = dCreateSphere(m.robot_space, shape.size.x()); break;
          case ShapeKind::kCapsule: g = dCreateCapsule(m.robot_space, shape.size.x(), shape.size.y()); break;
          case ShapeKind::kCylinder: g = dCreateCylinder(m.robot_space, shape.size.x(), shape.size.y()); break;
        }
        dGeomSetBody(g, body);
        const Eigen::Vector3d offset = shape.T_LS.translation() - link.p_LC;
        dGeomSetOffsetPosition(g, offset.x(), offset.y(), offset.z());
        dMatrix3 Rs;
        ToOde(shape.T_LS.linear(), Rs);
        dGeomSetOffsetRotation(g, Rs);
        ++geom_count;
      }
      m.bodies.push_back(body);
    }

    // Joints: body1 = child, body2 = parent, as SimSpark attaches them.
    for (const JointSpec& joint : robot.joints) {
      const Eigen::Isometry3d T_root_J = T_root_L[joint.parent_link] * joint.T_PJ;
      dBodyID child = m.bodies[joint.child_link], parent = m.bodies[joint.parent_link];
      dJointID j = nullptr;
      if (joint.type == JointType::kFixed) {
        j = dJointCreateFixed(m.world, nullptr);
        dJointAttach(j, child, parent);
        dJointSetFixed(j);
      } else {
        j = dJointCreateHinge(m.world, nullptr);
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
      m.joints.push_back(j);
    }
  } catch (const OdeFailure& failure) {
    throw std::runtime_error(std::string("world: ") + failure.message);
  }

  // Torso and feet (a foot is its link plus every link below it, e.g. a toe).
  const int torso = robot.FindLink(config_.sensors.torso_link);
  m.torso_link = torso >= 0 ? torso : 0;
  m.foot_of_link.assign(robot.links.size(), -1);
  for (int side = 0; side < 2; ++side) {
    const int foot = robot.FindLink(config_.sensors.foot_links[side]);
    m.foot_link[side] = foot;
    if (foot < 0) continue;
    m.foot_of_link[foot] = side;
    for (const JointSpec& joint : robot.joints)  // tree order: parents come first
      if (m.foot_of_link[joint.parent_link] == side) m.foot_of_link[joint.child_link] = side;
  }
  const size_t max_contacts = robot.links.size() * 8 * static_cast<size_t>(p.max_contacts_per_pair);
  m.feedback_pool.resize(max_contacts);
  m.contact_records.reserve(max_contacts);

  const size_t n = robot.actuated_joints.size();
  m.target_angle.assign(n, 0.0);
  m.target_velocity.assign(n, 0.0);
  m.velocity_command.assign(n, 0.0);
  m.velocity_in_flight.assign(n, 0.0);
  m.previous_perceived_angle.assign(n, 0.0);
  sensors_.joint_angle_rad.assign(n, 0.0);
  sensors_.joint_rate_radps.assign(n, 0.0);
  Beam(BeamPose{});
}

World::~World() {
  Impl& m = *impl_;
  if (m.contacts) dJointGroupDestroy(m.contacts);
  if (m.robot_space) dSpaceDestroy(m.robot_space);
  if (m.space) dSpaceDestroy(m.space);
  if (m.world) dWorldDestroy(m.world);
  if (m.threading && m.ode_failed) KeepUntilExit(m.threading);
  else if (m.threading) dThreadingFreeImplementation(m.threading);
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
    if (with_contacts)
      dSpaceCollide2(reinterpret_cast<dGeomID>(m.robot_space), m.ground, &m, &Impl::NearCallback);
    dWorldStep(m.world, config_.physics.step_s);
    dJointGroupEmpty(m.contacts);
  } catch (const OdeFailure&) {
    dead_ = true;
    m.ode_failed = true;
  }
}

StepStatus World::Step() {
  Impl& m = *impl_;
  if (dead_) return StepStatus::kNonFinite;
  const RobotModel& robot = *model_;
  const PhysicsConfig& p = config_.physics;
  StepStatus status = StepStatus::kOk;

  // Joint motors: one velocity per joint for the whole period. SimSpark timing applies what
  // the controller sent one cycle ago; ideal timing servos toward the target from the true
  // angle now.
  const bool simspark = config_.timing == Timing::kSimSpark;
  for (size_t i = 0; i < robot.actuated_joints.size(); ++i) {
    const int joint_index = robot.actuated_joints[i];
    const JointSpec& joint = robot.joints[joint_index];
    dJointID j = m.joints[joint_index];
    const double q = dJointGetHingeAngle(j);
    double v;
    if (simspark) {
      v = m.velocity_in_flight[i];
      if (std::isfinite(m.velocity_command[i])) {
        m.velocity_in_flight[i] = m.velocity_command[i];
      } else {
        status = StepStatus::kBadCommand;  // the joint keeps its previous command
      }
    } else {
      const double qd = dJointGetHingeAngleRate(j);
      v = m.target_velocity[i] + config_.servo.kp_per_s * (m.target_angle[i] - q) +
          config_.servo.kd * (m.target_velocity[i] - qd);
      if (!std::isfinite(v)) {
        status = StepStatus::kBadCommand;
        continue;
      }
    }
    v = std::clamp(v, -joint.velocity_limit_radps, joint.velocity_limit_radps);
    if (simspark) v = static_cast<float>(v);  // a hinge effector's value is a float
    const bool inside = joint.type == JointType::kContinuous || (q > joint.lower_rad && q < joint.upper_rad);
    if (config_.servo.gate_at_limits && !inside) continue;
    dJointSetHingeParam(j, dParamVel, v);
    if (v != 0.0) dBodyEnable(m.bodies[joint.child_link]);
  }

  const double dt = p.step_s / p.substeps;
  try {
    for (int sub = 0; sub < p.substeps; ++sub) {
      const bool last = sub + 1 == p.substeps;
      m.record_contacts = last;
      m.feedback_used = 0;
      m.contact_records.clear();
      dSpaceCollide2(reinterpret_cast<dGeomID>(m.robot_space), m.ground, &m, &Impl::NearCallback);
      if (p.self_collision) dSpaceCollide(m.robot_space, &m, &Impl::NearCallback);
      for (dBodyID body : m.bodies) {
        const dReal* v = dBodyGetLinearVel(body);
        const dReal* w = dBodyGetAngularVel(body);
        dBodyAddForce(body, -p.linear_drag * v[0], -p.linear_drag * v[1], -p.linear_drag * v[2]);
        dBodyAddTorque(body, -p.angular_drag * w[0], -p.angular_drag * w[1], -p.angular_drag * w[2]);
      }
      if (m.extra_torso_force.squaredNorm() > 0) {
        dBodyEnable(m.bodies[m.torso_link]);
        dBodyAddForce(m.bodies[m.torso_link], m.extra_torso_force.x(), m.extra_torso_force.y(),
                      m.extra_torso_force.z());
      }
      if (p.stepper == Stepper::kWorldStep) {
        dWorldStep(m.world, dt);
      } else {
        dWorldQuickStep(m.world, dt);
      }
      if (last) ReadSensors();
      dJointGroupEmpty(m.contacts);
    }
  } catch (const OdeFailure&) {
    dead_ = true;
    m.ode_failed = true;
    dJointGroupEmpty(m.contacts);
    return StepStatus::kOdeError;
  }
  m.extra_torso_force.setZero();
  ++step_count_;
  time_s_ = static_cast<double>(step_count_) * p.step_s;

  // Divergence check and trajectory hash over every body's state.
  uint64_t h = hash_;
  for (dBodyID body : m.bodies) {
    const dReal* parts[4] = {dBodyGetPosition(body), dBodyGetQuaternion(body), dBodyGetLinearVel(body),
                             dBodyGetAngularVel(body)};
    const int sizes[4] = {3, 4, 3, 3};
    for (int k = 0; k < 4; ++k) {
      for (int c = 0; c < sizes[k]; ++c) {
        const double value = parts[k][c];
        if (!std::isfinite(value) || (k >= 2 && std::abs(value) > kDivergedSpeed)) dead_ = true;
        uint64_t bits;
        std::memcpy(&bits, &value, sizeof(bits));
        h = (h ^ bits) * 0x100000001b3ull;
        h ^= h >> 29;
      }
    }
  }
  hash_ = h;
  if (dead_) return StepStatus::kNonFinite;

  const dReal* torso_p = dBodyGetPosition(m.bodies[m.torso_link]);
  const dReal* torso_R = dBodyGetRotation(m.bodies[m.torso_link]);
  if (torso_p[2] < config_.fall.min_torso_height_m || torso_R[10] < config_.fall.min_torso_up_z) fallen_ = true;
  if (fallen_) return StepStatus::kFell;
  return status;
}

void World::ReadSensors() {
  Impl& m = *impl_;
  const RobotModel& robot = *model_;
  const bool q = config_.sensors.quantize_like_simspark;
  const SensorNoise& noise = config_.sensors.noise;
  sensors_.time_s = static_cast<double>(step_count_ + 1) * config_.physics.step_s;
  const bool simspark = config_.timing == Timing::kSimSpark;
  for (size_t i = 0; i < robot.actuated_joints.size(); ++i) {
    dJointID j = m.joints[robot.actuated_joints[i]];
    const double angle = Quantize(dJointGetHingeAngle(j) + m.noise.Normal(noise.joint_angle_rad), kRadToDeg, q);
    sensors_.joint_angle_rad[i] = angle;
    if (simspark) {
      sensors_.joint_rate_radps[i] = (angle - m.previous_perceived_angle[i]) / config_.physics.step_s;
      m.previous_perceived_angle[i] = angle;
    } else {
      sensors_.joint_rate_radps[i] =
          Quantize(dJointGetHingeAngleRate(j) + m.noise.Normal(noise.joint_rate_radps), kRadToDeg, q);
    }
  }
  dBodyID torso = m.bodies[m.torso_link];
  const Eigen::Matrix3d R_WT = FromOde(dBodyGetRotation(torso));
  const Eigen::Vector3d w_T = R_WT.transpose() * Vec(dBodyGetAngularVel(torso));
  const Eigen::Vector3d v_W = Vec(dBodyGetLinearVel(torso));
  const Eigen::Vector3d a_W = (v_W - m.previous_torso_velocity) / config_.physics.step_s;
  m.previous_torso_velocity = v_W;
  const Eigen::Vector3d specific_force_T =
      R_WT.transpose() * (a_W - Eigen::Vector3d(0, 0, config_.physics.gravity_mps2));
  // SimSpark's accelerometer takes this difference before the physics step, so what it reports
  // after the step is the one taken a cycle earlier.
  Eigen::Vector3d accel_T = specific_force_T;
  if (simspark) std::swap(accel_T, m.accel_before_step_T);
  for (int k = 0; k < 3; ++k) {
    sensors_.gyro_T[k] = Quantize(w_T[k] + m.noise.Normal(noise.gyro_radps), kRadToDeg, q);
    sensors_.accel_T[k] = Quantize(accel_T[k] + m.noise.Normal(noise.accel_mps2), 1.0, q);
  }

  // Foot force and centre of pressure from the contact joints' feedback (force on body1). As
  // SimSpark's force resistance perceptor: the centre is the contact points' mean weighted by
  // each contact force's magnitude, and a foot whose contacts carry no force (a disabled body)
  // reports its last values.
  std::array<Eigen::Vector3d, 2> force_W{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::array<Eigen::Vector3d, 2> moment{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::array<double, 2> weight{0.0, 0.0};
  std::array<bool, 2> contact{false, false};
  for (const auto& record : m.contact_records) {
    const Eigen::Vector3d f = Vec(record.feedback->f1);
    force_W[record.foot] += f;
    const double magnitude = f.norm();
    moment[record.foot] += magnitude * record.p_W;
    weight[record.foot] += magnitude;
    contact[record.foot] = true;
  }
  for (int side = 0; side < 2; ++side) {
    FootSensor& s = sensors_.feet[side];
    s.in_contact = contact[side];
    if (m.foot_link[side] < 0 || !contact[side]) {
      s.force_F.setZero();
      s.force_W.setZero();
      s.cop_F.setZero();
      s.cop_W.setZero();
      continue;
    }
    if (!(weight[side] > 0)) continue;  // contacts without force: keep the last reading
    const int link = m.foot_link[side];
    dBodyID foot = m.bodies[link];
    const Eigen::Matrix3d R_WF = FromOde(dBodyGetRotation(foot));
    const Eigen::Vector3d p_WF = Vec(dBodyGetPosition(foot)) - R_WF * robot.links[link].p_LC;
    const Eigen::Vector3d cop_W = moment[side] / weight[side];
    Eigen::Vector3d f_noisy = force_W[side];
    for (int k = 0; k < 3; ++k) f_noisy[k] += m.noise.Normal(noise.foot_force_n);
    const Eigen::Vector3d f_F = R_WF.transpose() * f_noisy;
    const Eigen::Vector3d c_F = R_WF.transpose() * (cop_W - p_WF);
    for (int k = 0; k < 3; ++k) {
      s.force_F[k] = Quantize(f_F[k], 1.0, q);
      s.cop_F[k] = Quantize(c_F[k], 1.0, q);
    }
    s.force_W = f_noisy;
    s.cop_W = cop_W;
  }
}

void World::Beam(const BeamPose& pose) {
  Impl& m = *impl_;
  const RobotModel& robot = *model_;
  std::vector<double> q = pose.joint_angle_rad;
  q.resize(robot.actuated_joints.size(), 0.0);
  const auto T_root_L = robot.LinkPosesInRoot(q);
  Eigen::Isometry3d T_W_root = Eigen::Isometry3d::Identity();
  T_W_root.rotate(Eigen::AngleAxisd(pose.yaw_rad, Eigen::Vector3d::UnitZ()));
  double z = pose.torso_z_m;
  if (z < 0) {
    double lowest = 0.0;
    bool any = false;
    for (size_t i = 0; i < robot.links.size(); ++i) {
      for (const CollisionShape& shape : robot.links[i].collisions) {
        const Eigen::Isometry3d T = T_W_root * T_root_L[i] * shape.T_LS;
        double extent = 0.0;  // lowest point below the shape centre along world z
        const Eigen::Vector3d up = T.linear().transpose().col(2);  // world z in shape axes
        switch (shape.kind) {
          case ShapeKind::kBox:
            extent = 0.5 * (std::abs(up.x()) * shape.size.x() + std::abs(up.y()) * shape.size.y() +
                            std::abs(up.z()) * shape.size.z());
            break;
          case ShapeKind::kSphere: extent = shape.size.x(); break;
          case ShapeKind::kCapsule: extent = shape.size.x() + 0.5 * shape.size.y() * std::abs(up.z()); break;
          case ShapeKind::kCylinder:
            extent = 0.5 * shape.size.y() * std::abs(up.z()) +
                     shape.size.x() * std::sqrt(std::max(0.0, 1.0 - up.z() * up.z()));
            break;
        }
        const double bottom = T.translation().z() - extent;
        lowest = any ? std::min(lowest, bottom) : bottom;
        any = true;
      }
    }
    z = pose.clearance_m - lowest;
  }
  T_W_root.pretranslate(Eigen::Vector3d(pose.x_m, pose.y_m, z));
  for (size_t i = 0; i < robot.links.size(); ++i) {
    const Eigen::Isometry3d T_WL = T_W_root * T_root_L[i];
    const Eigen::Vector3d p = T_WL * robot.links[i].p_LC;
    dBodyID body = m.bodies[i];
    dBodySetPosition(body, p.x(), p.y(), p.z());
    dMatrix3 R;
    ToOde(T_WL.linear(), R);
    dBodySetRotation(body, R);
    dBodySetLinearVel(body, 0, 0, 0);
    dBodySetAngularVel(body, 0, 0, 0);
    dBodySetForce(body, 0, 0, 0);
    dBodySetTorque(body, 0, 0, 0);
    dBodyEnable(body);
  }
  for (size_t i = 0; i < robot.actuated_joints.size(); ++i) {
    dJointSetHingeParam(m.joints[robot.actuated_joints[i]], dParamVel, 0.0);
    m.target_angle[i] = q[i];
    m.target_velocity[i] = 0.0;
    m.velocity_command[i] = 0.0;
    m.velocity_in_flight[i] = 0.0;
  }
  m.extra_torso_force.setZero();
  m.previous_torso_velocity.setZero();
  m.accel_before_step_T = Eigen::Vector3d(0, 0, -config_.physics.gravity_mps2);
  m.contact_records.clear();
  time_s_ = 0.0;
  step_count_ = 0;
  fallen_ = false;
  hash_ = kHashSeed;
  ReadSensors();  // also remembers these angles for the next perceived rates
  sensors_.time_s = 0.0;
  if (config_.timing == Timing::kSimSpark)  // at rest after the beam
    std::fill(sensors_.joint_rate_radps.begin(), sensors_.joint_rate_radps.end(), 0.0);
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
  for (int side = 0; side < 2; ++side)
    if (m.foot_link[side] >= 0) g.T_WF[side] = link_pose(m.foot_link[side]);
  return g;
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
  SetSceneTorso(ground_truth().T_WT, &scene);
  return scene;
}

}  // namespace naowalk::sim
