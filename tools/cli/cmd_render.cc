// naowalk render: turns a "naowalk walk --log" CSV back into a video or a still frame. No physics
// runs: each frame is the logged torso pose and measured joint angles put through the robot
// model's kinematics (sim::SceneFromPose), with the run log's overlays (tools/loop/run_log.h),
// those "naowalk walk --video" draws.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/robot_model.h"
#include "sim/scene_from_pose.h"
#include "tools/cli/commands.h"
#include "tools/common/atomic_file.h"
#include "tools/common/progress.h"
#include "tools/common/summary.h"
#include "tools/loop/run_log.h"
#ifdef NAOWALK_HAVE_RENDER
#include "sim/render/image.h"
#include "sim/render/render_options.h"
#include "sim/render/renderer.h"
#include "sim/render/video_writer.h"
#endif

namespace naowalk::cli {
#ifdef NAOWALK_HAVE_RENDER
namespace {

using common::FormatDouble;

// The scene of log row `i`: the robot from its logged pose and angles, and the run log's overlays.
sim::SceneSnapshot FrameScene(const sim::RobotModel& model, const std::vector<loop::RunLogRow>& rows, size_t i) {
  const loop::RunLogRow& row = rows[i];
  sim::SceneSnapshot scene = sim::SceneFromPose(model, loop::RunLogTorsoPose(row), row.q_rad, row.t_s);
  scene.overlay = loop::RunLogOverlay(rows, i);
  return scene;
}

// The row whose time is nearest to t_s (rows are in increasing time).
size_t NearestRow(const std::vector<loop::RunLogRow>& rows, double t_s) {
  const auto after =
      std::lower_bound(rows.begin(), rows.end(), t_s, [](const loop::RunLogRow& row, double t) { return row.t_s < t; });
  if (after == rows.begin()) return 0;
  const size_t i = static_cast<size_t>(after - rows.begin());
  if (after == rows.end() || t_s - rows[i - 1].t_s <= after->t_s - t_s) return i - 1;
  return i;
}

}  // namespace
#endif

CommandLine RenderCommandLine() {
  CommandLine c("render", "--log RUN.csv (--video OUT.mp4 | --frame T OUT.png) [options]",
                "Draws a \"naowalk walk --log\" run as a video or a still frame, without simulating.");
  c.AddText("log", "RUN.csv", "the log to draw")
      .Required("a CSV log from \"naowalk walk --log\"")
      .AddText("video", "OUT.mp4", "write a video")
      .AddNumberAndPath("frame", "T OUT.png", "write the frame nearest log time T s", 0.0, 1e6)
      .Exclusive("video", "frame")
      .AddNumber("fps", "F", "video frames per second, 1 to 50 (default 25)", 1.0, 50.0)
      .AddText("size", "WxH", "image size in pixels (default 640x480)")
      .AddText("camera", "MODE", "follow, side or fixed (default follow)")
      .AddText("urdf", "F", "robot model of the log (default models/nao_type0.urdf)")
      .AddInteger("robot-type", "N", "models/nao_type<N>.urdf, N in 0..4", 0, 4)
      .Exclusive("urdf", "robot-type")
      .AddFlag("quiet", "no progress on standard error");
  return c;
}

int RunRender(const CommandLine& a) {
  if (!a.Has("video") && !a.Has("frame")) a.Fail("video", "either --video OUT.mp4 or --frame T OUT.png", "neither");
  const std::string out_path = a.Has("frame") ? a.Path("frame") : a.String("video", "");
  CheckOutputPath(a, a.Has("frame") ? "frame" : "video", out_path);
  const double fps = a.Number("fps", 25.0);
  const double frame_time_s = a.Number("frame", 0.0);
  const std::string urdf =
      a.Has("urdf") ? a.String("urdf", "") : DefaultModelPath(static_cast<int>(a.Integer("robot-type", 0)));
#ifndef NAOWALK_HAVE_RENDER
  (void)fps;
  (void)frame_time_s;
  throw std::runtime_error(
      "this naowalk was built without the renderer: install OSMesa and libpng "
      "(Debian libosmesa6-dev libpng-dev) and rebuild to render " +
      out_path);
#else
  render::RenderOptions options;
  std::pair<int, int> size;
  try {
    size = render::ParseImageSize(a.String("size", "640x480"));
  } catch (const std::invalid_argument& e) {
    FailOption(a, "size", e);
  }
  options.width = size.first;
  options.height = size.second;
  try {
    options.camera = render::ParseCameraMode(a.String("camera", "follow"));
  } catch (const std::invalid_argument& e) {
    FailOption(a, "camera", e);
  }

  const sim::RobotModel model = sim::LoadRobotModel(urdf);
  const std::string log_path = a.String("log", "");
  const std::vector<loop::RunLogRow> rows = loop::ReadRunLog(log_path, model);
  render::Renderer renderer(options);
  const double t_first = rows.front().t_s, t_last = rows.back().t_s;
  common::Progress progress(a.Flag("quiet"));

  common::Summary s;
  s.Add("log", log_path);
  s.Add("log_rows", static_cast<long long>(rows.size()));
  s.Add("log_seconds", t_first == t_last ? 0.0 : t_last - t_first);
  if (a.Has("frame")) {
    // Half a log period of slack either side: the nearest row then lies within the log.
    const double half_period = rows.size() > 1 ? 0.5 * (t_last - t_first) / static_cast<double>(rows.size() - 1) : 0.0;
    if (frame_time_s < t_first - half_period - 1e-9 || frame_time_s > t_last + half_period + 1e-9)
      a.Fail("frame", "a time in the log, [" + FormatDouble(t_first) + ", " + FormatDouble(t_last) + "] s",
             FormatDouble(frame_time_s));
    const size_t i = NearestRow(rows, frame_time_s);
    render::WritePng(out_path, renderer.Render(FrameScene(model, rows, i)));
    s.Add("frame", out_path);
    s.Add("frame_time_s", rows[i].t_s);
  } else {
    // Frame k shows the row nearest t_first + k / fps, up to the last row. Progress every 25
    // frames on a terminal, one line per second of video in a log.
    const long frames = 1 + static_cast<long>(std::floor((t_last - t_first) * fps + 1e-6));
    const long progress_every = progress.terminal() ? 25 : std::max(1L, std::lround(fps));
    render::VideoWriter writer(out_path, options.width, options.height, fps);
    for (long k = 0; k < frames; ++k) {
      const size_t i = NearestRow(rows, t_first + static_cast<double>(k) / fps);
      writer.AddFrame(renderer.Render(FrameScene(model, rows, i)));
      if ((k + 1) % progress_every == 0)
        progress.Update("[render] frame %ld/%ld  t=%5.2f s", k + 1, frames, rows[i].t_s);
    }
    writer.Close();
    progress.Finish();
    s.Add("video", out_path);
    s.Add("frames", static_cast<long long>(writer.frames_written()));
    s.Add("fps", fps);
  }
  s.Add("width", options.width);
  s.Add("height", options.height);
  s.Add("camera", std::string(render::CameraModeName(options.camera)));
  std::fputs(s.ToText().c_str(), stdout);
  return 0;
#endif
}

}  // namespace naowalk::cli
