#include "tools/agent/agent_run.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include "sim/beam.h"
#include "tools/agent/messages.h"
#include "tools/agent/server_link.h"
#include "tools/agent/settle.h"
#include "tools/common/fnv1a.h"
#include "tools/loop/episode.h"
#include "tools/loop/run_report.h"

namespace naowalk::agent {
namespace {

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
    truth.v_WT = started_ ? Eigen::Vector3d((truth.T_WT.translation() - previous) / loop::kControlPeriodS)
                          : Eigen::Vector3d::Zero();
    truth.w_WT = truth.T_WT.linear() * s.gyro_T;
    started_ = true;
  }

  bool from_server() const { return server_; }
  bool pose_seen() const { return pose_seen_; }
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
    case AgentStatus::kRelocated: return "relocated";
    case AgentStatus::kNoGroundTruth: return "no_ground_truth";
    case AgentStatus::kNotPlaced: return "not_placed";
  }
  return "unknown";
}

bool IsFault(AgentStatus status) { return status != AgentStatus::kOk && status != AgentStatus::kFell; }

namespace {

// The fastest a torso moves in one cycle under physics: a walk is below 1.5 m/s, a fall's
// torso below 3 m/s. A jump beyond this over the time between two poses is a relocation.
constexpr double kMaxTorsoSpeedMps = 5.0;
constexpr double kPoseResolutionM = 0.02;  // mypos has 2 decimals; a jump must exceed this too

// A perception without its leading (time (now X)): the server's clock runs from its start, before
// any agent connects, so two runs of one walk differ there alone.
std::string_view WithoutServerClock(std::string_view message) {
  if (message.rfind("(time ", 0) != 0) return message;
  const size_t end = message.find("))");
  return end == std::string_view::npos ? message : message.substr(end + 2);
}

}  // namespace

// What lasts from one walk to the next: the links, the reusable buffers, the team's side.
struct AgentSession::Connection {
  Connection(const std::vector<AgentJoint>& joints, const sim::RobotModel& model)
      : parser(joints, HasToes(joints)), conversion(model, joints), effectors(joints) {}

  std::unique_ptr<ServerLink> link, trainer;
  PerceptionParser parser;
  SensorConversion conversion;
  EffectorWriter effectors;
  Perception perception;
  std::string message;
  long messages_received = 0;
  bool handshake_done = false;
  bool broken = false;                 // a fault ended it: no later walk
  TeamSide side = TeamSide::kUnknown;  // as the server's game state names it after init
  TrainerMoveWriter move;
};

namespace {

// A server connection as the episode's robot (loop::Backend): the handshake (first walk), the
// placing and the settle in Start(), then one effector message and one perception per Step().
class ServerBackend : public loop::Backend {
 public:
  ServerBackend(const sim::RobotModel& model, const AgentOptions& options, AgentSession::Connection& c,
                AgentResult& result)
      : model_(model), options_(options), c_(c), result_(result) {
    c_.message.reserve(options.max_message_bytes < 4096 ? options.max_message_bytes : 4096);
    messages_at_start_ = c_.messages_received;
  }

  bool Start(uint64_t, const sim::BeamPose& beam, loop::ServoStage& servo) override {
    if (!c_.handshake_done) {
      if (!Handshake()) return false;
    } else if (!options_.trainer) {
      failed_ = AgentStatus::kNotPlaced;
      result_.error = c_.link->peer() + ": a later walk on the same connection needs the trainer (not --no-trainer)";
      return false;
    }
    if (!Place(beam)) return false;
    return Settle(beam, servo);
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
  // A server takes no forces from its agents: an episode refuses a scenario with pushes here.
  void Push(const Eigen::Vector3d&) override {}
  std::string name() const override {
    return "the server " + options_.host + ":" + std::to_string(options_.port) + " (an agent cannot push its robot)";
  }

  sim::StepStatus Step() override {
    if (!Send(c_.effectors.Write(*velocity_), "effectors") || !Receive()) return sim::StepStatus::kOk;
    ++result_.walk_ticks;
    c_.conversion.Convert(c_.perception, std::round((c_.perception.now_s - now_start_) * 100.0) / 100.0, sensors_);
    if (Relocated()) return sim::StepStatus::kOk;
    estimate_->Observe(c_.perception, sensors_);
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
  // scene -> P0, init -> P1, (syn) -> P2, which names the side; then the trainer connects.
  bool Handshake() {
    try {
      c_.link = std::make_unique<ServerLink>(options_.host, options_.port, static_cast<int>(options_.timeout_s * 1000),
                                             options_.max_message_bytes);
    } catch (const AgentError& e) {
      failed_ = AgentStatus::kNotConnected;
      result_.error = e.what();
      return false;
    }
    if (!Send(SceneMessage(options_.scene, options_.robot_type), "the scene") || !Receive() ||
        !Send(InitMessage(options_.unum, options_.team), "init") || !Receive())
      return false;
    c_.handshake_done = true;
    if (!options_.trainer) return true;
    if (!HoldCycle(nullptr)) return false;
    c_.side = c_.perception.side;
    if (c_.side == TeamSide::kRight) {
      failed_ = AgentStatus::kNotPlaced;
      result_.error = c_.link->peer() + ": the server put team " + options_.team +
                      " on the right side; the agent plays the left side's field frame (connect it first)";
      return false;
    }
    try {
      c_.trainer = std::make_unique<ServerLink>(options_.host, options_.monitor_port,
                                                static_cast<int>(options_.timeout_s * 1000), options_.max_message_bytes,
                                                "monitors (the trainer)");
    } catch (const AgentError& e) {
      failed_ = AgentStatus::kNotConnected;
      result_.error = std::string(e.what()) + "; --no-trainer plays without it";
      return false;
    }
    return true;
  }

  // The first placing: PlayOn, the ball out of the way, the robot hanging upright above the start
  // with its joints at rest; without the trainer, the beam.
  bool Place(const sim::BeamPose& beam) {
    const double yaw_deg = beam.yaw_rad * 180.0 / M_PI;
    if (!options_.trainer) return Send(BeamMessage(beam.x_m, beam.y_m, yaw_deg), "the beam") && Receive();
    beam_torso_ = BeamTorsoPosition(model_, beam);
    heading_deg_ = yaw_deg;
    const Eigen::Vector2d ball = BallPlace(beam.x_m, beam.y_m);
    return SendTrainer(TrainerPlayOnMessage() + TrainerBallMessage(ball.x(), ball.y()) + std::string(HangMessage())) &&
           HoldCycle(nullptr);
  }
  // The robot kept kHangM above naowalk's beam pose, at rest, by a trainer move every cycle
  // (in the connection's reused buffer: the settle allocates nothing per cycle).
  std::string_view HangMessage() {
    return c_.move.Write(options_.unum, c_.side, beam_torso_.x(), beam_torso_.y(), beam_torso_.z() + kHangM,
                         heading_deg_);
  }

  // Settle: the servo stage ramps from the perceived joint angles to the initial pose, then
  // holds it. With the trainer the robot hangs in the air meanwhile, so that it meets the ground
  // the way naowalk's world beams it: after the settle, a move to the beam pose, the joints at
  // the initial pose and every body at rest, whatever the walk before it did.
  bool Settle(const sim::BeamPose& beam, loop::ServoStage& servo) {
    const std::vector<double>& stand_pose = beam.joint_angle_rad;
    const Eigen::Isometry3d T_W_start =
        Eigen::Translation3d(beam.x_m, beam.y_m, 0.0) * Eigen::AngleAxisd(beam.yaw_rad, Eigen::Vector3d::UnitZ());
    estimate_ = std::make_unique<TruthEstimate>(model_, stand_pose, T_W_start);
    c_.conversion.Convert(c_.perception, 0.0, sensors_);
    estimate_->Observe(c_.perception, sensors_);
    const std::vector<double> from = sensors_.joint_angle_rad;
    std::vector<double> target(from.size()), velocity(from.size(), 0.0);
    const long settle_ticks = SettleTicks(options_.settle_s);
    for (long k = 0; k < settle_ticks; ++k) {
      SettleTarget(from, stand_pose, k, settle_ticks, target);
      servo.Compute(sensors_.joint_angle_rad, target, velocity);
      if (options_.trainer && !SendTrainer(HangMessage())) return false;
      if (!Send(c_.effectors.Write(velocity), "effectors") || !Receive()) return false;
      c_.conversion.Convert(c_.perception, 0.0, sensors_);
      estimate_->Observe(c_.perception, sensors_);
    }
    if (options_.trainer) {
      // The move acts in the cycle of the next agent message (the server reads its agents,
      // then its monitors) and shows in the perception after the one answering it.
      const Eigen::Vector3d& p = beam_torso_;
      if (!SendTrainer(c_.move.Write(options_.unum, c_.side, p.x(), p.y(), p.z(), heading_deg_))) return false;
      for (int k = 0; k < 2; ++k) {
        servo.Compute(sensors_.joint_angle_rad, stand_pose, velocity);
        if (!HoldCycle(&velocity)) return false;
        c_.conversion.Convert(c_.perception, 0.0, sensors_);
        estimate_->Observe(c_.perception, sensors_);
      }
    }
    servo.Reset();  // the walk's servo starts from nothing in flight, as in naowalk's world

    if (options_.require_ground_truth && !estimate_->pose_seen()) {
      failed_ = AgentStatus::kNoGroundTruth;
      result_.error = c_.link->peer() + ": --require-ground-truth: expected the robot's pose (a See with mypos and " +
                      "myorien) during the settle, got none in " +
                      std::to_string(c_.messages_received - messages_at_start_) +
                      " perceptions (docs/agent.md shows the scene settings that send it)";
      return false;
    }
    // The walk: time runs from the first walk perception's server time.
    walking_ = true;
    hash_ = common::Fnv1a64(WithoutServerClock(c_.message), hash_);
    now_start_ = c_.perception.now_s;
    sensors_.time_s = 0.0;
    estimate_->BeginWalk();
    result_.ground_truth_from_server = estimate_->from_server();
    // The server's pose is known now; odometry starts with the controller's first reply.
    have_truth_ = estimate_->from_server();
    if (have_truth_) estimate_->Fill(sensors_, loop::ControllerTelemetry{}, truth_);
    if (c_.perception.has_pose) last_pose_ = {c_.perception.mypos_m.x(), c_.perception.mypos_m.y(), 0.0};
    last_pose_now_ = c_.perception.now_s;
    have_last_pose_ = c_.perception.has_pose;
    return true;
  }

  // One cycle of `velocity` (nullptr: zero velocities).
  bool HoldCycle(const std::vector<double>* velocity) {
    static const std::vector<double> kNone;
    return Send(c_.effectors.Write(velocity ? *velocity : kNone), "effectors") && Receive();
  }

  // A walk perception whose pose jumped farther than physics moves a torso since the last pose.
  bool Relocated() {
    const Perception& p = c_.perception;
    if (!p.has_pose) return false;
    const Eigen::Vector3d now(p.mypos_m.x(), p.mypos_m.y(), 0.0);
    if (have_last_pose_) {
      const double dt = std::max(loop::kControlPeriodS, p.now_s - last_pose_now_);
      const double jump = (now - last_pose_).norm();
      if (jump > kMaxTorsoSpeedMps * dt + kPoseResolutionM) {
        failed_ = AgentStatus::kRelocated;
        char text[256];
        std::snprintf(text, sizeof(text),
                      "relocated at t = %.2f s: the server's pose jumped %.2f m in %.2f s (x %.2f -> %.2f, y %.2f -> "
                      "%.2f); the walk ends before it",
                      sensors_.time_s, jump, dt, last_pose_.x(), now.x(), last_pose_.y(), now.y());
        result_.error = c_.link->peer() + ": " + text;
        return true;
      }
    }
    last_pose_ = now;
    last_pose_now_ = p.now_s;
    have_last_pose_ = true;
    return false;
  }

  // One exchange with the server; on failure failed_ and result_.error say why.
  bool Send(std::string_view text, const char* what) {
    const LinkStatus status = c_.link->Send(text);
    if (status == LinkStatus::kOk) return true;
    failed_ = FromLink(status);
    result_.error = c_.link->peer() + ": sending " + what + ": " + c_.link->error();
    return false;
  }
  bool SendTrainer(std::string_view command) {
    const LinkStatus status = c_.trainer->Send(command);
    if (status == LinkStatus::kOk) return true;
    failed_ = FromLink(status);
    result_.error =
        c_.trainer->peer() + ": sending the trainer command " + std::string(command) + ": " + c_.trainer->error();
    return false;
  }
  bool Receive() {
    const LinkStatus status = c_.link->Receive(c_.message);
    if (status != LinkStatus::kOk) {
      failed_ = FromLink(status);
      result_.error = c_.link->peer() + ": message " + std::to_string(c_.messages_received) + ": " + c_.link->error();
      return false;
    }
    ++c_.messages_received;
    // The monitor's per-cycle state was sent before this perception: drop it.
    if (c_.trainer && c_.trainer->Discard() != LinkStatus::kOk) {
      failed_ = AgentStatus::kDisconnected;
      result_.error = c_.trainer->peer() + ": the trainer's connection: " + c_.trainer->error();
      return false;
    }
    if (walking_) hash_ = common::Fnv1a64(WithoutServerClock(c_.message), hash_);
    if (!c_.parser.Parse(c_.message, c_.perception)) {
      failed_ = AgentStatus::kMalformed;
      result_.error = c_.link->peer() + ": message " + std::to_string(c_.messages_received - 1) +
                      ": expected a perception, got a malformed one: " + c_.parser.error();
      return false;
    }
    return true;
  }

  const sim::RobotModel& model_;
  const AgentOptions& options_;
  AgentSession::Connection& c_;
  AgentResult& result_;
  sim::SensorReadings sensors_;
  uint64_t hash_ = common::kFnv1aOffset;
  bool walking_ = false, have_truth_ = false;
  AgentStatus failed_ = AgentStatus::kOk;
  std::unique_ptr<TruthEstimate> estimate_;
  double now_start_ = 0.0;
  long messages_at_start_ = 0;
  sim::GroundTruth truth_;
  const loop::ControllerTelemetry* telemetry_ = nullptr;
  const std::vector<double>* velocity_ = nullptr;
  Eigen::Vector3d last_pose_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d beam_torso_ = Eigen::Vector3d::Zero();  // naowalk's beam pose of the torso
  double heading_deg_ = 0.0;
  double last_pose_now_ = 0.0;
  bool have_last_pose_ = false;
};

}  // namespace

AgentSession::AgentSession(const sim::RobotModel& model, std::vector<AgentJoint> joints, AgentOptions options)
    : model_(model), joints_(std::move(joints)), options_(std::move(options)) {
  if (!IsValidTeamName(options_.team))
    throw std::invalid_argument("agent: --team: expected 1..64 letters, digits, '_' or '-', got \"" + options_.team +
                                "\"");
  if (!(options_.timeout_s > 0))
    throw std::invalid_argument("agent: --timeout-s: expected a positive number of seconds");
  connection_ = std::make_unique<Connection>(joints_, model_);
}

AgentSession::~AgentSession() = default;

AgentResult AgentSession::Run(const loop::Scenario& scenario, loop::Controller& controller) {
  AgentResult result;
  result.walk_index = walks_++;
  result.summary.scenario = scenario.name;
  ServerBackend server(model_, options_, *connection_, result);
  loop::Episode episode(server, scenario, controller, model_);  // refuses unresolved "params" steps
  if (connection_->broken) {
    result.status = AgentStatus::kNotConnected;
    result.error = options_.host + ":" + std::to_string(options_.port) +
                   ": the connection ended with an earlier walk's fault; no walk was played";
    return result;
  }
  loop::EpisodeOptions episode_options;
  episode_options.seconds = options_.seconds;
  episode_options.on_tick = options_.on_tick;
  const bool started = episode.Reset(0, episode_options);  // seed 0: the server owns its randomness
  if (started) {
    while (!episode.over() && episode.Tick()) {
    }
    result.summary = episode.Summary();
    result.summary.final_status = result.summary.fell ? sim::StepStatus::kFell : sim::StepStatus::kOk;
  }
  result.messages_received = connection_->messages_received;
  if (server.failed()) {
    result.status = server.failure();
    // A relocation or a refused walk leaves the protocol in step; any other fault does not.
    connection_->broken = result.status != AgentStatus::kRelocated && result.status != AgentStatus::kNoGroundTruth &&
                          result.status != AgentStatus::kNotPlaced;
    return result;
  }
  result.status = result.summary.fell ? AgentStatus::kFell : AgentStatus::kOk;
  return result;
}

AgentResult RunAgent(const sim::RobotModel& model, const std::vector<AgentJoint>& joints,
                     const loop::Scenario& scenario, loop::Controller& controller, const AgentOptions& options) {
  AgentSession session(model, joints, options);
  return session.Run(scenario, controller);
}

common::Summary AgentReport(const AgentResult& result, const AgentOptions& options, double wall_time_s,
                            const std::optional<loop::PolicyRecord>& policy) {
  const loop::RunSummary& r = result.summary;
  // seed 0: the server owns its randomness (beam noise); the timing is the server's own.
  common::Summary s = loop::RunReport(r, 0, "server", ToString(result.status), wall_time_s, policy);
  s.Add("ground_truth", result.ground_truth_from_server ? "server" : "odometry");
  s.Add("server", options.host + ":" + std::to_string(options.port));
  s.Add("trainer", options.trainer ? options.host + ":" + std::to_string(options.monitor_port) : std::string("none"));
  s.Add("robot_type", options.robot_type);
  s.Add("messages_received", static_cast<long long>(result.messages_received));
  s.Add("walk_ticks", static_cast<long long>(result.walk_ticks));
  s.Add("walk_index", result.walk_index);
  if (IsFault(result.status)) s.Add("error", result.error);
  return s;
}

std::string OwnHalfProblem(std::shared_ptr<const sim::RobotModel> model, const loop::Scenario& scenario,
                           loop::Controller& controller, double seconds) {
  constexpr double kMarginM = 0.1;
  double max_x = scenario.start_x_m, max_at_s = 0.0, first_x = 0.0, first_at_s = -1.0;
  if (scenario.start_x_m > -kMarginM) first_x = scenario.start_x_m, first_at_s = 0.0;
  loop::RunOptions options;
  options.seed = 0;
  options.seconds = seconds;
  options.on_tick = [&](const loop::TickView& v) {
    const double x = v.truth.T_WT.translation().x();
    if (x > -kMarginM && first_at_s < 0) first_x = x, first_at_s = v.time_s;
    if (x > max_x) max_x = x, max_at_s = v.time_s;
  };
  loop::ClosedLoop closed_loop(std::move(model), sim::WorldConfig{});
  closed_loop.Run(scenario, controller, options);
  if (first_at_s < 0) return "";
  char text[400];
  std::snprintf(text, sizeof(text),
                "scenario %s leaves the own half: naowalk's world puts the torso at x = %.2f m at t = %.2f s, and "
                "at x = %.2f m at t = %.2f s (within 0.1 m of the halfway line or past it); in play mode "
                "BeforeKickOff the server moves a player in the other half (x >= 0) back by 2.5 m. Run it with the "
                "trainer.",
                scenario.name.c_str(), first_x, first_at_s, max_x, max_at_s);
  return text;
}

}  // namespace naowalk::agent
