#include "tools/agent/agent_run.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "tools/agent/messages.h"
#include "tools/agent/server_link.h"
#include "tools/common/fnv1a.h"
#include "tools/loop/episode.h"

namespace naowalk::agent {
namespace {

constexpr double kStepS = 0.02;          // SimSpark's cycle
constexpr int kTiltWindow = 25;          // accelerometer ticks averaged for the up direction (0.5 s)
constexpr double kMinGravityMps2 = 1.0;  // a mean specific force below this gives no direction

double Yaw(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

// The torso pose an agent can know: position and heading from the server's mypos/myorien when
// it sends them, else from the controller's odometry placed at the beam pose; roll and pitch
// from the accelerometer's mean direction.
class TruthEstimate {
 public:
  TruthEstimate(const sim::RobotModel& model, const std::vector<double>& stand_pose, const Eigen::Isometry3d& T_W_start)
      : T_W_start_(T_W_start) {
    const auto T = model.LinkPosesInRoot(stand_pose);
    const int head = model.FindLink("head");
    if (head >= 0) p_T_head_ = T[static_cast<size_t>(head)] * model.links[static_cast<size_t>(head)].p_LC;
    // Standing height: the torso above the lowest point of the foot soles at the stand pose.
    double lowest = 0.0;
    for (const char* foot : {"lfoot", "rfoot"}) {
      const int link = model.FindLink(foot);
      if (link < 0) continue;
      for (const sim::CollisionShape& shape : model.links[static_cast<size_t>(link)].collisions)
        if (shape.kind == sim::ShapeKind::kBox)
          lowest =
              std::min(lowest, (T[static_cast<size_t>(link)] * shape.T_LS).translation().z() - 0.5 * shape.size.z());
    }
    stand_height_m_ = -lowest;
    accel_.fill(Eigen::Vector3d::Zero());
  }

  // Every perception, in order: the accelerometer's mean and the server's last pose.
  void Observe(const Perception& p, const sim::SensorReadings& s) {
    AddAccel(s.accel_T);
    if (p.has_pose) {
      pose_seen_ = true;
      mypos_m_ = p.mypos_m;
      myorien_deg_ = p.myorien_deg;
      pose_on_torso_ = p.pose_on_torso;
    }
  }
  // The source is chosen once, when the walk begins: the server's if it has sent a pose.
  void BeginWalk() { server_ = pose_seen_; }

  // Fills `truth` for the last perception observed (converted to `s`) and the telemetry `t`.
  void Fill(const sim::SensorReadings& s, const loop::ControllerTelemetry& t, sim::GroundTruth& truth) {
    Eigen::Vector3d g_T = accel_sum_ / static_cast<double>(std::max(1, accel_count_));
    up_z_ = g_T.norm() > kMinGravityMps2 ? g_T.normalized().z() : up_z_;
    const Eigen::Matrix3d R_tilt =
        g_T.norm() > kMinGravityMps2
            ? Eigen::Quaterniond::FromTwoVectors(g_T, Eigen::Vector3d::UnitZ()).toRotationMatrix()
            : Eigen::Matrix3d::Identity();
    const Eigen::Vector3d previous = truth.T_WT.translation();
    if (server_) {
      const double yaw = myorien_deg_ * M_PI / 180.0;
      yaw_rad_ = yaw;
      truth.T_WT.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_tilt;
      // A head camera's pose is the head's: the torso sits below it by the stand pose's offset.
      truth.T_WT.translation() = pose_on_torso_ ? mypos_m_ : mypos_m_ - truth.T_WT.linear() * p_T_head_;
      truth.p_WCom = truth.T_WT.translation();  // the agent knows no whole-body COM: the torso's
    } else {
      const double yaw = std::atan2(std::sin(t.left_foot.yaw_rad) + std::sin(t.right_foot.yaw_rad),
                                    std::cos(t.left_foot.yaw_rad) + std::cos(t.right_foot.yaw_rad));
      const Eigen::Matrix3d R_W_odometry = T_W_start_.linear();
      yaw_rad_ = Yaw(R_W_odometry) + yaw;
      truth.T_WT.linear() = R_W_odometry * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_tilt;
      truth.T_WT.translation() = T_W_start_ * Eigen::Vector3d(t.pelvis_est.x(), t.pelvis_est.y(), 0.0) +
                                 Eigen::Vector3d(0, 0, stand_height_m_);
      truth.p_WCom = T_W_start_ * t.pelvis_est;
    }
    for (int side = 0; side < 2; ++side) {
      const geometry::Pose2d& f = side == 0 ? t.left_foot : t.right_foot;
      truth.T_WF[static_cast<size_t>(side)] =
          T_W_start_ * Eigen::Translation3d(f.x_m, f.y_m, 0.0) * Eigen::AngleAxisd(f.yaw_rad, Eigen::Vector3d::UnitZ());
    }
    truth.time_s = s.time_s;
    truth.v_WT = started_ ? Eigen::Vector3d((truth.T_WT.translation() - previous) / kStepS) : Eigen::Vector3d::Zero();
    truth.w_WT = truth.T_WT.linear() * s.gyro_T;
    started_ = true;
  }

  bool from_server() const { return server_; }
  // The heading of the last Fill(): the server's myorien, or the odometry's, without the tilt.
  double yaw_rad() const { return yaw_rad_; }
  double up_z() const { return up_z_; }

 private:
  void AddAccel(const Eigen::Vector3d& a) {
    accel_sum_ += a - accel_[static_cast<size_t>(next_)];
    accel_[static_cast<size_t>(next_)] = a;
    next_ = (next_ + 1) % kTiltWindow;
    accel_count_ = std::min(accel_count_ + 1, kTiltWindow);
  }

  Eigen::Isometry3d T_W_start_;
  Eigen::Vector3d p_T_head_ = Eigen::Vector3d::Zero();
  double stand_height_m_ = 0.0;
  bool pose_seen_ = false, server_ = false, started_ = false;
  // The server's last pose (field frame, m and deg) and whether it was the torso's.
  Eigen::Vector3d mypos_m_ = Eigen::Vector3d::Zero();
  double myorien_deg_ = 0.0;
  bool pose_on_torso_ = false;
  std::array<Eigen::Vector3d, kTiltWindow> accel_;
  Eigen::Vector3d accel_sum_ = Eigen::Vector3d::Zero();
  int next_ = 0, accel_count_ = 0;
  double up_z_ = 1.0;
  double yaw_rad_ = 0.0;
};

AgentStatus FromLink(LinkStatus status) {
  switch (status) {
    case LinkStatus::kOk: return AgentStatus::kOk;
    case LinkStatus::kTimeout: return AgentStatus::kTimeout;
    case LinkStatus::kClosed: return AgentStatus::kDisconnected;
    case LinkStatus::kOversized: return AgentStatus::kOversized;
    case LinkStatus::kIoError: return AgentStatus::kIoError;
  }
  return AgentStatus::kIoError;
}

}  // namespace

const char* ToString(AgentStatus status) {
  switch (status) {
    case AgentStatus::kOk: return "ok";
    case AgentStatus::kFell: return "fell";
    case AgentStatus::kNotConnected: return "not_connected";
    case AgentStatus::kTimeout: return "timeout";
    case AgentStatus::kDisconnected: return "disconnected";
    case AgentStatus::kMalformed: return "malformed_message";
    case AgentStatus::kOversized: return "oversized_message";
    case AgentStatus::kIoError: return "io_error";
  }
  return "unknown";
}

bool IsFault(AgentStatus status) { return status != AgentStatus::kOk && status != AgentStatus::kFell; }

namespace {

// A server connection as the episode's robot (loop::Backend): the handshake and the settle in
// Start(), then one effector message and one perception per Step().
class ServerBackend : public loop::Backend {
 public:
  ServerBackend(const sim::RobotModel& model, const std::vector<AgentJoint>& joints, const AgentOptions& options,
                AgentResult& result)
      : model_(model),
        options_(options),
        result_(result),
        parser_(joints, HasToes(joints)),
        conversion_(model, joints),
        effectors_(joints) {
    message_.reserve(options.max_message_bytes < 4096 ? options.max_message_bytes : 4096);
  }

  bool Start(uint64_t, const sim::BeamPose& beam, loop::ServoStage& servo) override {
    try {
      link_ = std::make_unique<ServerLink>(options_.host, options_.port, static_cast<int>(options_.timeout_s * 1000),
                                           options_.max_message_bytes);
    } catch (const AgentError& e) {
      failed_ = AgentStatus::kNotConnected;
      result_.error = e.what();
      return false;
    }
    // Handshake: the scene (no syn: the server answers once the robot is built), init, beam.
    if (!Send(SceneMessage(options_.scene, options_.robot_type), "the scene") || !Receive() ||
        !Send(InitMessage(options_.unum, options_.team), "init") || !Receive() ||
        !Send(BeamMessage(beam.x_m, beam.y_m, beam.yaw_rad * 180.0 / M_PI), "the beam") || !Receive())
      return false;

    // Settle: the servo stage ramps from the perceived joint angles to the initial pose, then
    // holds it.
    const std::vector<double>& stand_pose = beam.joint_angle_rad;
    const Eigen::Isometry3d T_W_start =
        Eigen::Translation3d(beam.x_m, beam.y_m, 0.0) * Eigen::AngleAxisd(beam.yaw_rad, Eigen::Vector3d::UnitZ());
    estimate_ = std::make_unique<TruthEstimate>(model_, stand_pose, T_W_start);
    conversion_.Convert(perception_, 0.0, sensors_);
    estimate_->Observe(perception_, sensors_);
    const std::vector<double> from = sensors_.joint_angle_rad;
    std::vector<double> target(from.size()), velocity(from.size(), 0.0);
    const long settle_ticks = std::lround(std::max(0.0, options_.settle_s) / kStepS);
    const long ramp_ticks = std::max(1L, settle_ticks / 2);
    for (long k = 0; k < settle_ticks; ++k) {
      const double a = std::min(1.0, static_cast<double>(k + 1) / static_cast<double>(ramp_ticks));
      for (size_t i = 0; i < target.size(); ++i) target[i] = from[i] + a * (stand_pose[i] - from[i]);
      servo.Compute(sensors_.joint_angle_rad, target, velocity);
      if (!Send(effectors_.Write(velocity), "effectors") || !Receive()) return false;
      conversion_.Convert(perception_, 0.0, sensors_);
      estimate_->Observe(perception_, sensors_);
    }
    servo.Reset();  // the walk's servo starts from nothing in flight, as in naowalk's world

    // The walk: time runs from the first walk perception's server time.
    walking_ = true;
    hash_ = common::Fnv1a64(message_, hash_);
    now_start_ = perception_.now_s;
    sensors_.time_s = 0.0;
    estimate_->BeginWalk();
    result_.ground_truth_from_server = estimate_->from_server();
    // The server's pose is known now; odometry starts with the controller's first reply.
    have_truth_ = estimate_->from_server();
    if (have_truth_) estimate_->Fill(sensors_, loop::ControllerTelemetry{}, truth_);
    return true;
  }

  const sim::SensorReadings& sensors() const override { return sensors_; }

  void Send(const loop::ControllerOutput& out, const std::vector<double>& velocity_radps) override {
    telemetry_ = &out.telemetry;
    if (!have_truth_) {
      estimate_->Fill(sensors_, out.telemetry, truth_);
      have_truth_ = true;
    }
    velocity_ = &velocity_radps;
  }
  void Push(const Eigen::Vector3d&) override {}  // a server takes no pushes from its agents

  sim::StepStatus Step() override {
    if (!Send(effectors_.Write(*velocity_), "effectors") || !Receive()) return sim::StepStatus::kOk;
    ++result_.walk_ticks;
    conversion_.Convert(perception_, std::round((perception_.now_s - now_start_) * 100.0) / 100.0, sensors_);
    estimate_->Observe(perception_, sensors_);
    estimate_->Fill(sensors_, *telemetry_, truth_);
    return fallen() ? sim::StepStatus::kFell : sim::StepStatus::kOk;
  }

  const sim::GroundTruth& truth() const override { return truth_; }
  double heading_rad() const override { return estimate_->yaw_rad(); }
  bool fallen() const override {
    const bool low = estimate_->from_server() && truth_.T_WT.translation().z() < options_.fall.min_torso_height_m;
    return low || estimate_->up_z() < options_.fall.min_torso_up_z;
  }
  double time_s() const override { return sensors_.time_s; }
  uint64_t trajectory_hash() const override { return hash_; }
  bool failed() const override { return failed_ != AgentStatus::kOk; }
  AgentStatus failure() const { return failed_; }

 private:
  static bool HasToes(const std::vector<AgentJoint>& joints) {
    for (const AgentJoint& j : joints)
      if (j.perceptor == "llj7" || j.perceptor == "rlj7") return true;
    return false;
  }
  // One exchange with the server; on failure failed_ and result_.error say why.
  bool Send(std::string_view text, const char* what) {
    const LinkStatus status = link_->Send(text);
    if (status == LinkStatus::kOk) return true;
    failed_ = FromLink(status);
    result_.error = link_->peer() + ": sending " + what + ": " + link_->error();
    return false;
  }
  bool Receive() {
    const LinkStatus status = link_->Receive(message_);
    if (status != LinkStatus::kOk) {
      failed_ = FromLink(status);
      result_.error = link_->peer() + ": message " + std::to_string(result_.messages_received) + ": " + link_->error();
      return false;
    }
    ++result_.messages_received;
    if (walking_) hash_ = common::Fnv1a64(message_, hash_);
    if (!parser_.Parse(message_, perception_)) {
      failed_ = AgentStatus::kMalformed;
      result_.error = link_->peer() + ": message " + std::to_string(result_.messages_received - 1) +
                      ": expected a perception, got a malformed one: " + parser_.error();
      return false;
    }
    return true;
  }

  const sim::RobotModel& model_;
  const AgentOptions& options_;
  AgentResult& result_;
  std::unique_ptr<ServerLink> link_;
  PerceptionParser parser_;
  SensorConversion conversion_;
  EffectorWriter effectors_;
  Perception perception_;
  sim::SensorReadings sensors_;
  std::string message_;
  uint64_t hash_ = common::kFnv1aOffset;
  bool walking_ = false, have_truth_ = false;
  AgentStatus failed_ = AgentStatus::kOk;
  std::unique_ptr<TruthEstimate> estimate_;
  double now_start_ = 0.0;
  sim::GroundTruth truth_;
  const loop::ControllerTelemetry* telemetry_ = nullptr;
  const std::vector<double>* velocity_ = nullptr;
};

}  // namespace

AgentResult RunAgent(const sim::RobotModel& model, const std::vector<AgentJoint>& joints,
                     const loop::Scenario& scenario, loop::Controller& controller, const AgentOptions& options) {
  if (!IsValidTeamName(options.team))
    throw std::invalid_argument("agent: --team: expected 1..64 letters, digits, '_' or '-', got \"" + options.team +
                                "\"");
  if (!(options.timeout_s > 0))
    throw std::invalid_argument("agent: --timeout-s: expected a positive number of seconds");
  AgentResult result;
  ServerBackend server(model, joints, options, result);
  loop::Episode episode(server, scenario, controller, model);  // refuses unresolved "params" steps
  loop::EpisodeOptions episode_options;
  episode_options.seconds = options.seconds;
  episode_options.on_tick = options.on_tick;
  if (!episode.Reset(0, episode_options)) {  // seed 0: the server owns its randomness
    result.status = server.failure();        // no walk was played
    result.summary.scenario = scenario.name;
    return result;
  }
  while (!episode.over() && episode.Tick()) {
  }
  result.summary = episode.Summary();
  result.summary.final_status = result.summary.fell ? sim::StepStatus::kFell : sim::StepStatus::kOk;
  if (server.failed()) {
    result.status = server.failure();
    return result;
  }
  result.status = result.summary.fell ? AgentStatus::kFell : AgentStatus::kOk;
  return result;
}

}  // namespace naowalk::agent
