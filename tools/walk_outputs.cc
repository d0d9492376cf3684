#include "tools/walk_outputs.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "sim/scene_from_pose.h"
#include "tools/commands.h"
#include "tools/common/atomic_file.h"
#include "tools/common/summary.h"
#include "walk/nao_joints.h"
#ifdef NAOWALK_HAVE_RENDER
#include "sim/render/image.h"
#include "sim/render/renderer.h"
#include "sim/render/video_writer.h"
#endif

namespace naowalk::cli {

using common::FormatDouble;

struct WalkOutputs::Video {
#ifdef NAOWALK_HAVE_RENDER
  render::RenderOptions options;
  std::unique_ptr<render::Renderer> renderer;
  std::unique_ptr<render::VideoWriter> writer;
  int ticks_per_frame = 2;
  std::vector<std::array<double, 3>> com_trace, zmp_trace;
#endif
};

namespace {

void AppendRow(std::string& out, const std::vector<double>& values) {
  for (size_t i = 0; i < values.size(); ++i) {
    out += FormatDouble(values[i]);
    out += i + 1 < values.size() ? "," : "\n";
  }
}

}  // namespace

WalkOutputs::WalkOutputs(const common::CliArgs& a, const sim::RobotModel& model, double seconds)
    : model_(&model), video_(std::make_unique<Video>()) {
  log_path_ = a.String("log", "");
  golden_path_ = a.String("golden", "");
  check_path_ = a.String("check", "");
  video_path_ = a.String("video", "");
  tolerance_ = a.Number("tolerance", 0.0, 0.0, 1e3);
  if (a.Has("frame")) {
    frame_time_s_ = a.Number("frame", 0.0, 0.0, seconds);
    if (a.positional().size() != 1) a.Fail("frame", "a time and a PNG path (--frame T OUT.png)", "no path");
    frame_path_ = a.positional()[0];
  } else if (!a.positional().empty()) {
    a.Fail("scenario", "no positional arguments", common::QuoteInput(a.positional()[0]));
  }
  for (const std::string* p : {&log_path_, &golden_path_, &video_path_, &frame_path_})
    if (!p->empty()) common::CheckDirectoryWritable(common::DirectoryOf(*p));
  if (!check_path_.empty()) {
    if (!std::ifstream(check_path_)) a.Fail("check", "a readable golden file", "no such file \"" + check_path_ + "\"");
    golden_ = loop::ParseGoldenRun(common::ReadFile(check_path_), check_path_);
  }
  for (int idx : model.actuated_joints) joint_names_.push_back(model.joints[idx].name);
  if (!log_path_.empty()) {
    log_ = "t,phase,pelvis_ref_x,pelvis_ref_y,pelvis_est_x,pelvis_est_y,com_true_x,com_true_y,zmp_ref_x,zmp_ref_y,"
           "zmp_meas_x,zmp_meas_y,lfoot_x,lfoot_y,lfoot_yaw,rfoot_x,rfoot_y,rfoot_yaw,support";
    for (const auto& n : joint_names_) log_ += ",q_target_" + n;
    for (const auto& n : joint_names_) log_ += ",q_" + n;
    log_ += ",torso_x,torso_y,torso_z,torso_qw,torso_qx,torso_qy,torso_qz\n";
  }
  const bool want_video = !video_path_.empty() || !frame_path_.empty();
#ifdef NAOWALK_HAVE_RENDER
  if (want_video) {
    const auto size = render::ParseImageSize(a.String("size", "640x480"));
    video_->options.width = size.first;
    video_->options.height = size.second;
    video_->options.camera = render::ParseCameraMode(a.String("camera", "follow"));
    const double fps = a.Number("fps", 25.0, 1.0, 50.0);
    video_->ticks_per_frame = std::max(1, static_cast<int>(std::lround(1.0 / (fps * 0.02))));
    video_->renderer = std::make_unique<render::Renderer>(video_->options);
    if (!video_path_.empty())
      video_->writer = std::make_unique<render::VideoWriter>(video_path_, size.first, size.second,
                                                             1.0 / (0.02 * video_->ticks_per_frame));
  }
#else
  if (want_video) a.Fail(video_path_.empty() ? "frame" : "video", "a build with OSMesa (libosmesa6-dev)", "a build without the renderer");
#endif
}

WalkOutputs::~WalkOutputs() = default;

void WalkOutputs::WriteEffectiveConfig(const loop::Scenario& scenario, const walk::WalkParams& params,
                                       const sim::WorldConfig& world, const loop::NoiseConfig& noise, uint64_t seed) {
  std::string first;
  for (const std::string* p : {&log_path_, &golden_path_, &video_path_, &frame_path_})
    if (first.empty() && !p->empty()) first = *p;
  if (first.empty()) return;
  auto indent = [](const std::string& yaml) {
    std::string out = "  ";
    for (char c : yaml) {
      out += c;
      if (c == '\n') out += "  ";
    }
    return out.substr(0, out.size() - 2);
  };
  std::ostringstream o;
  o << "# effective configuration of this naowalk walk run\nseed: " << seed << "\nscenario: " << scenario.name
    << "\nseconds: " << FormatDouble(scenario.seconds) << "\nstart: {x_m: " << FormatDouble(scenario.start_x_m)
    << ", y_m: " << FormatDouble(scenario.start_y_m) << ", yaw_rad: " << FormatDouble(scenario.start_yaw_rad)
    << "}\nwalk_params:\n" << indent(loop::WalkParamsToYaml(params)) << "world:\n" << indent(sim::WorldConfigToYaml(world))
    << "noise:\n" << indent(loop::NoiseConfigToYaml(noise));
  common::WriteFileAtomically(first + ".config.yaml", o.str());
}

void WalkOutputs::OnTick(const loop::TickView& v) {
  const sim::GroundTruth& truth = v.truth;
  if (!have_start_) {
    // Start frame: the torso at the first tick, yaw only. Truth is logged in it, so it lines
    // up with the controller's odometry frame.
    const double yaw = std::atan2(truth.T_WT.linear()(1, 0), truth.T_WT.linear()(0, 0));
    T_start_ = Eigen::Translation3d(truth.T_WT.translation().x(), truth.T_WT.translation().y(), 0) *
               Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
    have_start_ = true;
  }
  const Eigen::Quaterniond q(truth.T_WT.linear());
  const Eigen::Vector3d& p = truth.T_WT.translation();
  if (!golden_path_.empty() || !check_path_.empty())
    trajectory_.push_back({v.time_s, p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z(), truth.p_WCom.x(),
                           truth.p_WCom.y(), truth.p_WCom.z()});
  const loop::ControllerTelemetry& t = v.output.telemetry;
  if (!log_path_.empty()) {
    const Eigen::Vector3d com_start = T_start_.inverse() * truth.p_WCom;
    log_ += FormatDouble(v.time_s) + "," + t.phase + ",";
    std::vector<double> row{t.pelvis_ref.x(), t.pelvis_ref.y(), t.pelvis_est.x(), t.pelvis_est.y(), com_start.x(), com_start.y(),
                            t.zmp_ref.x(), t.zmp_ref.y(), t.zmp_meas.x(), t.zmp_meas.y(), t.left_foot.x_m,
                            t.left_foot.y_m, t.left_foot.yaw_rad, t.right_foot.x_m, t.right_foot.y_m, t.right_foot.yaw_rad,
                            static_cast<double>(t.support_foot)};
    for (double x : v.output.q_target) row.push_back(x);
    for (double x : v.sensors.joint_angle_rad) row.push_back(x);
    for (double x : {p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()}) row.push_back(x);
    AppendRow(log_, row);
  }
#ifdef NAOWALK_HAVE_RENDER
  Video& video = *video_;
  if (!video.renderer) return;
  auto to_field = [&](double x, double y, double z) {
    const Eigen::Vector3d w = T_start_ * Eigen::Vector3d(x, y, z);
    return std::array<double, 3>{w.x(), w.y(), w.z()};
  };
  const double start_yaw = std::atan2(T_start_.linear()(1, 0), T_start_.linear()(0, 0));
  video.com_trace.push_back({truth.p_WCom.x(), truth.p_WCom.y(), 0.002});
  const auto zmp = to_field(t.zmp_meas.x(), t.zmp_meas.y(), 0.002);
  video.zmp_trace.push_back(zmp);
  const bool frame_tick = !frame_path_.empty() && std::abs(v.time_s - frame_time_s_) < 0.01 + 1e-9;
  if (v.tick % video.ticks_per_frame != 0 && !frame_tick) return;
  // A server's robot is drawn from its logged pose, as naowalk render draws a log.
  sim::SceneSnapshot scene =
      v.world ? v.world->Snapshot() : sim::SceneFromPose(*model_, truth.T_WT, v.sensors.joint_angle_rad, v.time_s);
  auto& o = scene.overlay;
  for (const geometry::Pose2d* f : {&t.left_foot, &t.right_foot, &t.next_foothold}) {
    const auto w = to_field(f->x_m, f->y_m, 0);
    o.planned_footholds.push_back({w[0], w[1], f->yaw_rad + start_yaw});
  }
  const size_t keep = 250;
  o.com_trace.assign(video.com_trace.size() > keep ? video.com_trace.end() - keep : video.com_trace.begin(),
                     video.com_trace.end());
  o.zmp_trace.assign(video.zmp_trace.size() > keep ? video.zmp_trace.end() - keep : video.zmp_trace.begin(),
                     video.zmp_trace.end());
  o.support_foot = t.support_foot;
  if (t.support_foot >= 0) {
    const geometry::Pose2d& f = t.support_foot == 0 ? t.left_foot : t.right_foot;
    o.support_foot_p_W = to_field(f.x_m, f.y_m, 0.001);
  }
  o.phase = t.phase;
  o.speed_x_mps = truth.v_WT.x();
  const render::Image image = video.renderer->Render(scene);
  if (video.writer && v.tick % video.ticks_per_frame == 0) video.writer->AddFrame(image);
  if (frame_tick) {
    render::WritePng(frame_path_, image);
    frame_path_.clear();
  }
#endif
}

int WalkOutputs::Finish(const loop::RunSummary& r) {
#ifdef NAOWALK_HAVE_RENDER
  if (video_->writer) video_->writer->Close();
  if (!frame_path_.empty())
    throw std::runtime_error(frame_path_ + ": the run ended before --frame time " + FormatDouble(frame_time_s_) + " s");
#endif
  if (!log_path_.empty()) common::WriteFileAtomically(log_path_, log_);
  loop::GoldenRun run;
  run.fell = r.fell;
  run.steps = r.steps;
  run.sim_time_s = r.sim_time_s;
  run.trajectory_hash = r.trajectory_hash;
  run.rows = std::move(trajectory_);
  if (!golden_path_.empty()) {
    common::WriteFileAtomically(golden_path_, loop::GoldenRunToText(run));
    std::printf("golden: %s\n", golden_path_.c_str());
  }
  if (check_path_.empty()) return 0;

  // Compare against the golden file: exactly by default, else within the tolerance.
  if (const auto difference = loop::FirstGoldenDifference(golden_, run, tolerance_)) {
    std::printf("check: FAILED against %s: %s\n", check_path_.c_str(), difference->c_str());
    return 3;
  }
  std::printf("check: OK against %s (%zu ticks, %s)\n", check_path_.c_str(), run.rows.size(),
              tolerance_ == 0 ? "exact" : ("tolerance " + FormatDouble(tolerance_)).c_str());
  return 0;
}

void AddRunSummary(const loop::RunSummary& r, long long seed, const std::string& timing, const std::string& status,
                   double wall, common::Summary& s) {
  s.Add("scenario", r.scenario);
  s.Add("seed", seed);
  s.Add("timing", timing);
  s.Add("sim_time_s", r.sim_time_s);
  s.Add("fell", r.fell);
  s.Add("fall_time_s", r.fall_time_s);
  s.Add("distance_x_m", r.distance_x_m);
  s.Add("deviation_y_m", r.deviation_y_m);
  s.Add("heading_change_rad", r.heading_change_rad);
  s.Add("mean_speed_x_mps", r.mean_speed_x_mps);
  s.Add("body_forward_m", r.body_forward_m);
  s.Add("body_left_m", r.body_left_m);
  s.Add("progress", r.progress);
  s.Add("off_course_m", r.off_course_m);
  s.Add("progress_rate", r.progress_rate);
  s.Add("steps", r.steps);
  s.Add("status", status);
  s.Add("fitness", r.fitness);
  s.Add("wall_time_s", wall);
  s.Add("realtime_factor", wall > 0 ? r.sim_time_s / wall : 0.0);
  s.AddHash("trajectory_hash", r.trajectory_hash);
}

}  // namespace naowalk::cli
