#include "tools/agent/agent_run.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "sim/agent_servo.h"
#include "tools/agent/messages.h"
#include "tools/agent/server_link.h"
#include "tools/common/fnv1a.h"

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

AgentResult RunAgent(const sim::RobotModel& model, const std::vector<AgentJoint>& joints,
                     const loop::Scenario& scenario, loop::Controller& controller, const AgentOptions& options) {
  if (!IsValidTeamName(options.team))
    throw std::invalid_argument("agent: --team: expected 1..64 letters, digits, '_' or '-', got \"" + options.team +
                                "\"");
  if (!(options.timeout_s > 0))
    throw std::invalid_argument("agent: --timeout-s: expected a positive number of seconds");
  if (scenario.HasParamsSteps())
    throw std::invalid_argument("agent: scenario " + scenario.name +
                                ": commands: expected concrete steps, got \"params\" entries; resolve them with "
                                "loop::ResolveParamsSteps first");
  AgentResult result;
  loop::RunSummary& summary = result.summary;
  summary.scenario = scenario.name;
  const auto fault = [&](AgentStatus status, const std::string& what) {
    result.status = status;
    result.error = what;
    return result;
  };

  std::unique_ptr<ServerLink> link;
  try {
    link = std::make_unique<ServerLink>(options.host, options.port, static_cast<int>(options.timeout_s * 1000),
                                        options.max_message_bytes);
  } catch (const AgentError& e) {
    return fault(AgentStatus::kNotConnected, e.what());
  }
  bool has_toes = false;
  for (const AgentJoint& j : joints) has_toes = has_toes || j.perceptor == "llj7" || j.perceptor == "rlj7";
  PerceptionParser parser(joints, has_toes);
  SensorConversion conversion(model, joints);
  EffectorWriter effectors(joints);
  Perception perception;
  sim::SensorReadings sensors;
  std::string message;
  message.reserve(options.max_message_bytes < 4096 ? options.max_message_bytes : 4096);
  uint64_t hash = common::kFnv1aOffset;
  bool walking = false;
  AgentStatus failed = AgentStatus::kOk;

  // One exchange with the server; on failure `failed` and result.error say why.
  const auto send = [&](std::string_view text, const char* what) {
    const LinkStatus status = link->Send(text);
    if (status == LinkStatus::kOk) return true;
    failed = FromLink(status);
    result.error = link->peer() + ": sending " + what + ": " + link->error();
    return false;
  };
  const auto receive = [&]() {
    const LinkStatus status = link->Receive(message);
    if (status != LinkStatus::kOk) {
      failed = FromLink(status);
      result.error = link->peer() + ": message " + std::to_string(result.messages_received) + ": " + link->error();
      return false;
    }
    ++result.messages_received;
    if (walking) hash = common::Fnv1a64(message, hash);
    if (!parser.Parse(message, perception)) {
      failed = AgentStatus::kMalformed;
      result.error = link->peer() + ": message " + std::to_string(result.messages_received - 1) +
                     ": expected a perception, got a malformed one: " + parser.error();
      return false;
    }
    return true;
  };

  // Handshake: the scene (no syn: the server answers once the robot is built), init, beam.
  const std::vector<double> stand_pose = controller.InitialPose();
  const double beam_x = scenario.start_x_m, beam_y = scenario.start_y_m;
  if (!send(SceneMessage(options.scene, options.robot_type), "the scene") || !receive() ||
      !send(InitMessage(options.unum, options.team), "init") || !receive() ||
      !send(BeamMessage(beam_x, beam_y, scenario.start_yaw_rad * 180.0 / M_PI), "the beam") || !receive())
    return fault(failed, result.error);

  // Settle: ramp from the perceived joint angles to the initial pose, then hold it.
  Eigen::Isometry3d T_W_start =
      Eigen::Translation3d(beam_x, beam_y, 0.0) * Eigen::AngleAxisd(scenario.start_yaw_rad, Eigen::Vector3d::UnitZ());
  TruthEstimate estimate(model, stand_pose, T_W_start);
  sim::AgentServo servo(
      model, sim::AgentServoSettings{options.settle_servo.kp_per_s, options.settle_servo.latency_compensation, kStepS});
  conversion.Convert(perception, 0.0, sensors);
  estimate.Observe(perception, sensors);
  const std::vector<double> from = sensors.joint_angle_rad;
  std::vector<double> target(from.size()), velocity(from.size(), 0.0);
  const long settle_ticks = std::lround(std::max(0.0, options.settle_s) / kStepS);
  const long ramp_ticks = std::max(1L, settle_ticks / 2);
  for (long k = 0; k < settle_ticks; ++k) {
    const double a = std::min(1.0, static_cast<double>(k + 1) / static_cast<double>(ramp_ticks));
    for (size_t i = 0; i < target.size(); ++i) target[i] = from[i] + a * (stand_pose[i] - from[i]);
    servo.Compute(sensors.joint_angle_rad, target, velocity);
    if (!send(effectors.Write(velocity), "effectors") || !receive()) return fault(failed, result.error);
    conversion.Convert(perception, 0.0, sensors);
    estimate.Observe(perception, sensors);
  }

  // The walk: time runs from the first walk perception's server time.
  walking = true;
  hash = common::Fnv1a64(message, hash);
  controller.Reset();
  const double now_start = perception.now_s;
  sensors.time_s = 0.0;
  loop::ControllerOutput out;
  out.q_target = stand_pose;
  out.joint_velocity_radps.assign(stand_pose.size(), 0.0);
  sim::GroundTruth truth;
  estimate.BeginWalk();
  result.ground_truth_from_server = estimate.from_server();
  // The server's pose is known now; odometry starts with the controller's first tick.
  if (estimate.from_server()) estimate.Fill(sensors, out.telemetry, truth);
  const double seconds = options.seconds >= 0 ? options.seconds : scenario.seconds;
  const long ticks = std::lround(seconds / kStepS);
  Eigen::Vector3d start = truth.T_WT.translation(), previous_position = start, end = start;
  double previous_yaw = estimate.yaw_rad(), heading = 0.0;
  bool have_start = estimate.from_server();
  for (long k = 0; k < ticks; ++k) {
    const loop::StepCommand command = scenario.CommandAt(sensors.time_s);
    controller.Tick(sensors, command, out);
    summary.controller_fault = summary.controller_fault || out.telemetry.fault;
    summary.steps = out.telemetry.step_count;
    if (!have_start) {
      estimate.Fill(sensors, out.telemetry, truth);
      start = previous_position = end = truth.T_WT.translation();
      previous_yaw = estimate.yaw_rad();
      have_start = true;
    }
    if (!send(effectors.Write(out.joint_velocity_radps), "effectors") || !receive()) break;
    ++result.walk_ticks;
    conversion.Convert(perception, std::round((perception.now_s - now_start) * 100.0) / 100.0, sensors);
    estimate.Observe(perception, sensors);
    estimate.Fill(sensors, out.telemetry, truth);
    const double yaw = estimate.yaw_rad();
    heading += std::remainder(yaw - previous_yaw, 2.0 * M_PI);
    previous_yaw = yaw;
    const Eigen::Vector3d d = truth.T_WT.translation() - previous_position;
    summary.body_forward_m += std::cos(yaw) * d.x() + std::sin(yaw) * d.y();
    summary.body_left_m += -std::sin(yaw) * d.x() + std::cos(yaw) * d.y();
    previous_position = end = truth.T_WT.translation();
    summary.sim_time_s = sensors.time_s;
    if (options.on_tick)
      options.on_tick(loop::TickView{static_cast<int>(k), sensors.time_s, sensors, truth, command, out, nullptr});
    const bool low = estimate.from_server() && truth.T_WT.translation().z() < options.fall.min_torso_height_m;
    if (low || estimate.up_z() < options.fall.min_torso_up_z) {
      summary.fell = true;
      summary.fall_time_s = sensors.time_s;
      break;
    }
  }
  summary.distance_x_m = end.x() - start.x();
  summary.deviation_y_m = end.y() - start.y();
  summary.heading_change_rad = heading;
  loop::ScoreObjective(scenario, summary);
  summary.final_status = summary.fell ? sim::StepStatus::kFell : sim::StepStatus::kOk;
  summary.trajectory_hash = hash;
  if (failed != AgentStatus::kOk) return fault(failed, result.error);
  result.status = summary.fell ? AgentStatus::kFell : AgentStatus::kOk;
  return result;
}

}  // namespace naowalk::agent
