#include "sim/world.h"

#include <ode/ode.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/scene_from_pose.h"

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

constexpr uint64_t kHashSeed = 0xcbf29ce484222325ull;
constexpr double kDivergedSpeed = 1e4;  // m/s or rad/s: anything faster is a blown-up world
// ODE's auto-disable thresholds (dWorldCreate's defaults, stored squared as ODE stores them).
constexpr double kAutoDisableSpeedSq = 0.01 * 0.01;

uint64_t HashBits(uint64_t h, double value) {
  uint64_t bits;
  std::memcpy(&bits, &value, sizeof(bits));
  h = (h ^ bits) * 0x100000001b3ull;
  return h ^ (h >> 29);
}

// Every number and name of the model that shapes its world, for WorldState::origin.
uint64_t HashModel(const RobotModel& model) {
  uint64_t h = kHashSeed;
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

  std::vector<dBodyID> bodies;   // per link
  std::vector<dJointID> joints;  // per model joint
  // Ideal timing: the in-world servo's targets. SimSpark timing: the velocities received this
  // cycle (velocity_command) and those received one cycle earlier, which act in this step.
  std::vector<double> target_angle, target_velocity, velocity_command, velocity_in_flight;
  Eigen::Vector3d extra_torso_force = Eigen::Vector3d::Zero();
  int torso_link = 0;
  std::array<int, 2> foot_link{-1, -1};
  std::vector<int> foot_of_link;  // per link: 0 left, 1 right, -1 none
  std::vector<dGeomID> geoms;     // the robot's geoms; each one's data is its index

  // SimSpark's auto-disable, done here rather than by ODE so that its countdowns can be saved:
  // ODE's own (dInternalHandleAutoDisabling, one velocity sample) step for step, run just before
  // each ODE step. A body enabled again by ODE's islands keeps its countdown, as in ODE.
  bool auto_disable = false;
  int idle_steps = 0;
  double idle_time_s = 0.0;
  std::vector<int> steps_left;
  std::vector<double> time_left_s;

  struct ContactRecord {
    int foot;
    Eigen::Vector3d p_W;
    dJointFeedback* feedback;
  };
  std::vector<dJointFeedback> feedback_pool;
  std::vector<ContactRecord> contact_records;
  size_t feedback_used = 0;
  bool record_contacts = false;

  SensedState sensed;  // what the sensors sense, filled from the bodies after each step

  const PhysicsConfig* physics = nullptr;
  dSurfaceParameters surface{};

  void AutoDisable(double dt) {
    if (!auto_disable) return;
    for (size_t i = 0; i < bodies.size(); ++i) {
      dBodyID body = bodies[i];
      if (dBodyGetNumJoints(body) == 0 || !dBodyIsEnabled(body)) continue;  // ODE: not in mid-air
      const dReal* v = dBodyGetLinearVel(body);
      const dReal* w = dBodyGetAngularVel(body);
      const bool idle = !(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] > kAutoDisableSpeedSq) &&
                        !(w[0] * w[0] + w[1] * w[1] + w[2] * w[2] > kAutoDisableSpeedSq);
      if (idle) {
        --steps_left[i];
        time_left_s[i] -= dt;
      } else {
        steps_left[i] = idle_steps;
        time_left_s[i] = idle_time_s;
      }
      if (steps_left[i] <= 0 && time_left_s[i] <= 0) {
        dBodyDisable(body);
        dBodySetLinearVel(body, 0, 0, 0);
        dBodySetAngularVel(body, 0, 0, 0);
      }
    }
  }

  static void NearCallback(void* data, dGeomID a, dGeomID b) { static_cast<Impl*>(data)->Collide(a, b); }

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
  sensor_settings_ = SensorModelSettingsOf(config_);
  const RobotModel& robot = *model_;
  const PhysicsConfig& p = config_.physics;
  try {
    m.world = dWorldCreate();
    dWorldSetGravity(m.world, 0, 0, p.gravity_mps2);
    dWorldSetCFM(m.world, p.world_cfm);
    dWorldSetERP(m.world, p.world_erp);
    dWorldSetAutoDisableFlag(m.world, 0);  // Impl::AutoDisable does it (p.auto_disable)
    m.auto_disable = p.auto_disable;
    m.idle_steps = dWorldGetAutoDisableSteps(m.world);
    m.idle_time_s = dWorldGetAutoDisableTime(m.world);
    dWorldSetContactSurfaceLayer(m.world, p.contact_surface_layer_m);
    dWorldSetQuickStepNumIterations(m.world, p.quickstep_iterations);
    m.threading = dThreadingAllocateSelfThreadedImplementation();
    dWorldSetStepThreadingImplementation(m.world, dThreadingImplementationGetFunctions(m.threading), m.threading);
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
      dMassSetParameters(&mass, link.mass_kg, 0, 0, 0, link.I_C(0, 0), link.I_C(1, 1), link.I_C(2, 2), link.I_C(0, 1),
                         link.I_C(0, 2), link.I_C(1, 2));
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
        dGeomSetData(g, reinterpret_cast<void*>(static_cast<intptr_t>(m.geoms.size())));
        m.geoms.push_back(g);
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
  m.steps_left.assign(robot.links.size(), m.idle_steps);
  m.time_left_s.assign(robot.links.size(), m.idle_time_s);
  m.sensed.joint_angle_rad.assign(n, 0.0);
  m.sensed.joint_rate_radps.assign(n, 0.0);
  m.sensed.contacts.reserve(max_contacts);
  for (int side = 0; side < 2; ++side) m.sensed.has_foot[side] = m.foot_link[side] >= 0;
  sensor_state_ = InitialSensorState(n, seed);

  auto origin = std::make_shared<WorldStateOrigin>();
  origin->model_name = robot.name;
  origin->model_source = robot.source;
  origin->link_count = robot.links.size();
  origin->joint_count = robot.joints.size();
  origin->actuated_count = n;
  origin->model_hash = HashModel(robot);
  origin->config_yaml = WorldConfigToYaml(config_);
  origin_ = std::move(origin);
  Beam(BeamPose{});
}

World::~World() {
  Impl& m = *impl_;
  if (m.contacts) dJointGroupDestroy(m.contacts);
  if (m.robot_space) dSpaceDestroy(m.robot_space);
  if (m.space) dSpaceDestroy(m.space);
  if (m.world) dWorldDestroy(m.world);
  if (m.threading && m.ode_failed)
    KeepUntilExit(m.threading);
  else if (m.threading)
    dThreadingFreeImplementation(m.threading);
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
    if (with_contacts) dSpaceCollide2(reinterpret_cast<dGeomID>(m.robot_space), m.ground, &m, &Impl::NearCallback);
    m.AutoDisable(config_.physics.step_s);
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
    if (v != 0.0) EnableBody(static_cast<size_t>(joint.child_link));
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
        EnableBody(static_cast<size_t>(m.torso_link));
        dBodyAddForce(m.bodies[m.torso_link], m.extra_torso_force.x(), m.extra_torso_force.y(),
                      m.extra_torso_force.z());
      }
      m.AutoDisable(dt);
      if (p.stepper == Stepper::kWorldStep) {
        dWorldStep(m.world, dt);
      } else {
        dWorldQuickStep(m.world, dt);
      }
      if (last) ReadSensors(static_cast<double>(step_count_ + 1) * p.step_s, false);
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

void World::EnableBody(size_t link) {
  Impl& m = *impl_;
  dBodyEnable(m.bodies[link]);
  m.steps_left[link] = m.idle_steps;
  m.time_left_s[link] = m.idle_time_s;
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
  sensed.R_WT = FromOde(dBodyGetRotation(torso));
  sensed.w_WT = Vec(dBodyGetAngularVel(torso));
  sensed.v_WT = Vec(dBodyGetLinearVel(torso));
  for (int side = 0; side < 2; ++side) {
    const int link = m.foot_link[side];
    if (link < 0) continue;
    dBodyID foot = m.bodies[link];
    sensed.R_WF[side] = FromOde(dBodyGetRotation(foot));
    sensed.p_WF[side] = Vec(dBodyGetPosition(foot)) - sensed.R_WF[side] * robot.links[link].p_LC;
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

void World::Beam(const BeamPose& pose) {
  Impl& m = *impl_;
  const RobotModel& robot = *model_;
  const std::vector<Eigen::Isometry3d> T_WL = BeamLinkPoses(robot, pose);
  for (size_t i = 0; i < robot.links.size(); ++i) {
    const Eigen::Vector3d p = T_WL[i] * robot.links[i].p_LC;
    dBodyID body = m.bodies[i];
    dBodySetPosition(body, p.x(), p.y(), p.z());
    dMatrix3 R;
    ToOde(T_WL[i].linear(), R);
    dBodySetRotation(body, R);
    dBodySetLinearVel(body, 0, 0, 0);
    dBodySetAngularVel(body, 0, 0, 0);
    dBodySetForce(body, 0, 0, 0);
    dBodySetTorque(body, 0, 0, 0);
    EnableBody(i);
  }
  for (size_t i = 0; i < robot.actuated_joints.size(); ++i) {
    dJointSetHingeParam(m.joints[robot.actuated_joints[i]], dParamVel, 0.0);
    m.target_angle[i] = i < pose.joint_angle_rad.size() ? pose.joint_angle_rad[i] : 0.0;
    m.target_velocity[i] = 0.0;
    m.velocity_command[i] = 0.0;
    m.velocity_in_flight[i] = 0.0;
  }
  m.extra_torso_force.setZero();
  m.contact_records.clear();
  time_s_ = 0.0;
  step_count_ = 0;
  fallen_ = false;
  hash_ = kHashSeed;
  ReadSensors(config_.physics.step_s, true);  // also remembers these angles for the next rates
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

namespace {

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

void CheckOrigin(const WorldStateOrigin& mine, const std::shared_ptr<const WorldStateOrigin>& theirs) {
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

}  // namespace

WorldState World::SaveState() const {
  const Impl& m = *impl_;
  WorldState s;
  s.origin = origin_;
  s.bodies.resize(m.bodies.size());
  for (size_t i = 0; i < m.bodies.size(); ++i) {
    dBodyID body = m.bodies[i];
    BodyState& b = s.bodies[i];
    CopyOut(dBodyGetPosition(body), b.p_W);
    CopyOut(dBodyGetQuaternion(body), b.q_WB);
    CopyOut(dBodyGetRotation(body), b.R_WB);
    CopyOut(dBodyGetLinearVel(body), b.v_W);
    CopyOut(dBodyGetAngularVel(body), b.w_W);
    CopyOut(dBodyGetForce(body), b.force_W);
    CopyOut(dBodyGetTorque(body), b.torque_W);
    b.enabled = dBodyIsEnabled(body) != 0;
    b.auto_disable_steps_left = m.steps_left[i];
    b.auto_disable_time_left_s = m.time_left_s[i];
  }
  // Collision order: a geom moved since the last collision goes to the front of its space, and
  // the contacts, so the solver's rows, follow this order.
  const int geom_count = dSpaceGetNumGeoms(m.robot_space);
  s.geom_order.resize(static_cast<size_t>(geom_count));
  for (int k = 0; k < geom_count; ++k)
    s.geom_order[k] = static_cast<int>(reinterpret_cast<intptr_t>(dGeomGetData(dSpaceGetGeom(m.robot_space, k))));
  s.motor_velocity_radps.resize(m.joints.size());
  for (size_t i = 0; i < m.joints.size(); ++i)
    s.motor_velocity_radps[i] =
        dJointGetType(m.joints[i]) == dJointTypeHinge ? dJointGetHingeParam(m.joints[i], dParamVel) : 0.0;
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
  return s;
}

void World::RestoreState(const WorldState& s) {
  Impl& m = *impl_;
  CheckOrigin(*origin_, s.origin);
  const std::string where = "World::RestoreState: ";
  if (m.ode_failed)
    throw std::runtime_error(where + "this world died of an ODE error and cannot step again; restore into a new World");
  const size_t n = m.target_angle.size();
  auto check_size = [&](const char* field, size_t got, size_t expected) {
    if (got != expected)
      throw std::invalid_argument(where + field + ": expected " + std::to_string(expected) + " entries, got " +
                                  std::to_string(got));
  };
  check_size("bodies", s.bodies.size(), m.bodies.size());
  check_size("geom_order", s.geom_order.size(), m.geoms.size());
  check_size("motor_velocity_radps", s.motor_velocity_radps.size(), m.joints.size());
  check_size("target_angle_rad", s.target_angle_rad.size(), n);
  check_size("target_velocity_radps", s.target_velocity_radps.size(), n);
  check_size("velocity_command_radps", s.velocity_command_radps.size(), n);
  check_size("velocity_in_flight_radps", s.velocity_in_flight_radps.size(), n);
  check_size("sensors.previous_perceived_angle_rad", s.sensors.previous_perceived_angle_rad.size(), n);
  check_size("sensors.readings.joint_angle_rad", s.sensors.readings.joint_angle_rad.size(), n);
  check_size("sensors.readings.joint_rate_radps", s.sensors.readings.joint_rate_radps.size(), n);
  std::vector<bool> seen(m.geoms.size(), false);
  for (int g : s.geom_order) {
    if (g < 0 || static_cast<size_t>(g) >= m.geoms.size() || seen[g])
      throw std::invalid_argument(where + "geom_order: expected each geom index below " +
                                  std::to_string(m.geoms.size()) + " once, got " + std::to_string(g));
    seen[g] = true;
  }

  try {
    dRandSetSeed(s.ode_random_seed);
    for (size_t i = 0; i < m.bodies.size(); ++i) {
      dBodyID body = m.bodies[i];
      const BodyState& b = s.bodies[i];
      if (!SetOrientationExactly(body, b))
        throw std::runtime_error(where + "body " + std::to_string(i) + ": ODE did not keep its orientation");
      dBodySetPosition(body, b.p_W[0], b.p_W[1], b.p_W[2]);  // after R: the geoms follow
      dBodySetLinearVel(body, b.v_W[0], b.v_W[1], b.v_W[2]);
      dBodySetAngularVel(body, b.w_W[0], b.w_W[1], b.w_W[2]);
      dBodySetForce(body, b.force_W[0], b.force_W[1], b.force_W[2]);
      dBodySetTorque(body, b.torque_W[0], b.torque_W[1], b.torque_W[2]);
      if (b.enabled)
        dBodyEnable(body);
      else
        dBodyDisable(body);
      m.steps_left[i] = b.auto_disable_steps_left;
      m.time_left_s[i] = b.auto_disable_time_left_s;
    }
    // The saved collision order: each geom added goes to the front, so the last one first.
    for (dGeomID g : m.geoms) dSpaceRemove(m.robot_space, g);
    for (auto it = s.geom_order.rbegin(); it != s.geom_order.rend(); ++it) dSpaceAdd(m.robot_space, m.geoms[*it]);
    for (size_t i = 0; i < m.joints.size(); ++i)
      if (dJointGetType(m.joints[i]) == dJointTypeHinge)
        dJointSetHingeParam(m.joints[i], dParamVel, s.motor_velocity_radps[i]);
  } catch (const OdeFailure& failure) {
    throw std::runtime_error(where + failure.message);
  }
  m.target_angle = s.target_angle_rad;
  m.target_velocity = s.target_velocity_radps;
  m.velocity_command = s.velocity_command_radps;
  m.velocity_in_flight = s.velocity_in_flight_radps;
  m.extra_torso_force = s.torso_force_W;
  m.contact_records.clear();
  sensor_state_ = s.sensors;
  step_count_ = s.step_count;
  time_s_ = static_cast<double>(step_count_) * config_.physics.step_s;
  fallen_ = s.fallen;
  dead_ = s.dead;
  hash_ = s.trajectory_hash;
}

}  // namespace naowalk::sim
