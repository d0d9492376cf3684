#include "tools/cli/walk_outputs.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "sim/input_file.h"
#include "sim/scene_from_pose.h"
#include "sim/strict_yaml.h"
#include "tools/cli/commands.h"
#include "tools/common/atomic_file.h"
#include "tools/common/summary.h"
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
#endif
};

void AddWalkOutputOptions(common::CommandLine& c, bool agent) {
  c.AddText("log", "OUT.csv",
            agent ? "per-tick log, as naowalk walk writes it"
                  : "per-tick log for tools/scripts/plot.py walk and naowalk render");
  if (agent) return;  // the agent adds --json after its own options
  c.AddText("json", "OUT", "the summary as JSON (- for standard output)")
      .AddText("golden", "F", "record the trajectory as a golden run")
      .AddText("check", "F", "compare with a golden run; exit 3 if it differs")
      .Exclusive("golden", "check")
      .AddNumber("tolerance", "T", "allowed difference for --check (default 0: bit for bit)", 0.0, 1e3)
      .AddText("video", "OUT.mp4", "render a video (needs a build with OSMesa)")
      .AddNumber("fps", "F", "video frames per second, 1 to 50 (default 25)", 1.0, 50.0)
      .AddText("size", "WxH", "video or frame size in pixels (default 640x480)")
      .AddText("camera", "MODE", "follow, side or fixed (default follow)")
      .AddNumberAndPath("frame", "T OUT.png", "a still frame at simulated time T s", 0.0, 3600.0);
}

WalkOutputs::WalkOutputs(const common::CommandLine& a, const sim::RobotModel& model, double seconds)
    : recorder_(model), model_(&model), video_(std::make_unique<Video>()) {
  // The agent declares --log only.
  auto text = [&](const char* name) { return a.Declares(name) ? a.String(name, "") : std::string(); };
  log_path_ = text("log");
  golden_path_ = text("golden");
  check_path_ = text("check");
  video_path_ = text("video");
  tolerance_ = a.Declares("tolerance") ? a.Number("tolerance", 0.0) : 0.0;
  if (a.Declares("frame") && a.Has("frame")) {
    frame_time_s_ = a.Number("frame", 0.0);
    if (frame_time_s_ > seconds)
      a.Fail("frame", "a number in [0, " + FormatDouble(seconds) + "] s (the run's length)",
             common::QuoteInput(a.String("frame", "")));
    frame_path_ = a.Path("frame");
  }
  for (const std::string* p : {&log_path_, &golden_path_, &video_path_, &frame_path_})
    if (!p->empty()) common::CheckDirectoryWritable(common::DirectoryOf(*p));
  if (!check_path_.empty()) {
    if (const auto why = UnreadableFileReason(check_path_))
      a.Fail("check", "a readable golden file", *why + " \"" + check_path_ + "\"");
    golden_ = loop::ParseGoldenRun(common::ReadFile(check_path_), check_path_);
  }
  if (!log_path_.empty()) log_ = loop::RunLogHeader(model);
  const bool want_video = !video_path_.empty() || !frame_path_.empty();
#ifdef NAOWALK_HAVE_RENDER
  if (want_video) {
    std::pair<int, int> size;
    try {
      size = render::ParseImageSize(a.String("size", "640x480"));
    } catch (const std::invalid_argument& e) {
      FailOption(a, "size", e);
    }
    video_->options.width = size.first;
    video_->options.height = size.second;
    try {
      video_->options.camera = render::ParseCameraMode(a.String("camera", "follow"));
    } catch (const std::invalid_argument& e) {
      FailOption(a, "camera", e);
    }
    const double fps = a.Number("fps", 25.0);
    video_->ticks_per_frame = std::max(1, static_cast<int>(std::lround(1.0 / (fps * 0.02))));
    video_->renderer = std::make_unique<render::Renderer>(video_->options);
    if (!video_path_.empty())
      video_->writer = std::make_unique<render::VideoWriter>(video_path_, size.first, size.second,
                                                             1.0 / (0.02 * video_->ticks_per_frame));
  }
#else
  if (want_video)
    a.Fail(video_path_.empty() ? "frame" : "video", "a build with OSMesa (libosmesa6-dev)",
           "a build without the renderer");
#endif
}

WalkOutputs::~WalkOutputs() = default;

void WalkOutputs::WriteEffectiveConfig(const loop::Scenario& scenario, double seconds, const std::string& controller,
                                       const walk::WalkParams& params, const sim::WorldConfig& world,
                                       const loop::NoiseConfig& noise, uint64_t seed,
                                       const std::optional<loop::PolicyRecord>& policy) {
  std::string first;
  for (const std::string* p : {&log_path_, &golden_path_, &video_path_, &frame_path_})
    if (first.empty() && !p->empty()) first = *p;
  if (first.empty()) return;
  sim::YamlWriter w;
  w.Key("seed", static_cast<unsigned long long>(seed))
      .Key("scenario", scenario.name)
      .Key("seconds", seconds)
      .Key("controller", controller);
  AddPolicyKeys(policy, w);
  w.BeginMap("start")
      .Key("x_m", scenario.start_x_m)
      .Key("y_m", scenario.start_y_m)
      .Key("yaw_rad", scenario.start_yaw_rad)
      .EndMap();
  w.Document("walk_params", loop::WalkParamsToYaml(params))
      .Document("world", sim::WorldConfigToYaml(world))
      .Document("noise", loop::NoiseConfigToYaml(noise));
  common::WriteFileAtomically(first + ".config.yaml",
                              "# effective configuration of this naowalk walk run\n" + w.Finish());
}

void WalkOutputs::OnTick(const loop::TickView& v) {
  const sim::GroundTruth& truth = v.truth;
  const Eigen::Quaterniond q(truth.T_WT.linear());
  const Eigen::Vector3d& p = truth.T_WT.translation();
  if (!golden_path_.empty() || !check_path_.empty())
    trajectory_.push_back({v.time_s, p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z(), truth.p_WCom.x(),
                           truth.p_WCom.y(), truth.p_WCom.z()});
#ifdef NAOWALK_HAVE_RENDER
  const bool want_video = video_->renderer != nullptr;
#else
  const bool want_video = false;
#endif
  if (log_path_.empty() && !want_video) return;
  loop::RunLogRow row = recorder_.Record(v);
  if (!log_path_.empty()) loop::AppendRunLogLine(row, log_);
  if (!want_video) return;
#ifdef NAOWALK_HAVE_RENDER
  Video& video = *video_;
  window_.Add(std::move(row));
  const bool frame_tick = !frame_path_.empty() && std::abs(v.time_s - frame_time_s_) < 0.01 + 1e-9;
  if (v.tick % video.ticks_per_frame != 0 && !frame_tick) return;
  // A server's robot is drawn from its logged pose, as naowalk render draws a log; the
  // overlays are the log's, as naowalk render draws them.
  sim::SceneSnapshot scene =
      v.world ? v.world->Snapshot() : sim::SceneFromPose(*model_, truth.T_WT, v.sensors.joint_angle_rad, v.time_s);
  scene.overlay = window_.Overlay();
  const render::Image image = video.renderer->Render(scene);
  if (video.writer && v.tick % video.ticks_per_frame == 0) video.writer->AddFrame(image);
  if (frame_tick) {
    render::WritePng(frame_path_, image);
    frame_path_.clear();
  }
#endif
}

std::function<void(const loop::TickView&)> WalkOutputs::Observer(common::Progress& progress, const std::string& tag,
                                                                 const std::string& scenario, double seconds) {
  const double every_s = progress.terminal() ? seconds / 10.0 : 1.0;
  return [this, &progress, tag, scenario, every_s, next_s = every_s](const loop::TickView& view) mutable {
    OnTick(view);
    if (progress.quiet() || view.time_s < next_s - 1e-9) return;
    next_s += every_s;
    const Eigen::Vector3d& p = view.truth.T_WT.translation();
    progress.Update("[%s %s] t=%5.2f s  x=%+6.3f m  y=%+6.3f m  phase=%-6s", tag.c_str(), scenario.c_str(), view.time_s,
                    p.x(), p.y(), view.output.telemetry.phase);
  };
}

int WalkOutputs::Finish(const loop::RunSummary& r, std::FILE* text_out) {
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
    std::fprintf(text_out, "golden: %s\n", golden_path_.c_str());
  }
  if (check_path_.empty()) return 0;

  // Compare against the golden file: exactly by default, else within the tolerance.
  if (const auto difference = loop::FirstGoldenDifference(golden_, run, tolerance_)) {
    std::fprintf(text_out, "check: FAILED against %s: %s\n", check_path_.c_str(), difference->c_str());
    return 3;
  }
  std::fprintf(text_out, "check: OK against %s (%zu ticks, %s)\n", check_path_.c_str(), run.rows.size(),
               tolerance_ == 0 ? "exact" : ("tolerance " + FormatDouble(tolerance_)).c_str());
  return 0;
}

}  // namespace naowalk::cli
