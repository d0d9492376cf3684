// naowalk render: turns a "naowalk walk --log" CSV back into a video or a still frame. No physics
// runs: each frame is the logged torso pose and measured joint angles put through the robot
// model's kinematics (sim::SceneFromPose), with the logged walk overlays.
#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "sim/robot_model.h"
#include "sim/scene_from_pose.h"
#include "tools/commands.h"
#include "tools/common/atomic_file.h"
#include "tools/common/cli_args.h"
#include "tools/common/progress.h"
#include "tools/common/summary.h"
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

// The numeric columns render reads, besides t, phase and the q_<Joint> angles.
constexpr const char* kNumericColumns[] = {
    "com_true_x", "com_true_y", "zmp_meas_x", "zmp_meas_y", "lfoot_x",  "lfoot_y",  "lfoot_yaw",
    "rfoot_x",    "rfoot_y",    "rfoot_yaw",  "support",    "torso_x",  "torso_y",  "torso_z",
    "torso_qw",   "torso_qx",   "torso_qy",   "torso_qz"};

// Traces keep the last 5 s at the log's 50 Hz, as "naowalk walk --video" does.
constexpr size_t kTraceRows = 250;
// A logged torso quaternion is unit to 1e-15; anything further off is not a rotation.
constexpr double kQuaternionNormTolerance = 1e-6;

// One tick of the log: the columns render reads, by name, plus the phase text.
struct LogRow {
  int line = 0;  // 1-based line in the file, for messages
  double t = 0.0;
  std::string phase;
  std::map<std::string, double> value;
  std::vector<double> q;  // measured joint angles, model order
};

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> fields(1);
  for (char c : line) {
    if (c == ',') {
      fields.emplace_back();
    } else if (c != '\r') {
      fields.back() += c;
    }
  }
  return fields;
}

// Reads every row of a "naowalk walk --log" file. Strict: throws std::runtime_error naming the
// file, line and column for a missing file, a missing column, a row of the wrong width, a
// value that is not a finite number, times that do not increase, or a log without rows.
std::vector<LogRow> ReadLog(const std::string& path, const sim::RobotModel& model) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": expected a readable CSV log from \"naowalk walk --log\", got no such file");
  std::string line;
  if (!std::getline(in, line))
    throw std::runtime_error(path + ":1: expected a header line, got an empty file");
  const std::vector<std::string> header = SplitCsv(line);
  std::map<std::string, size_t> column;
  for (size_t i = 0; i < header.size(); ++i) column.emplace(header[i], i);
  auto find = [&](const std::string& name) {
    const auto it = column.find(name);
    if (it == column.end())
      throw std::runtime_error(path + ":1: expected a column \"" + name + "\" in the header, got none (" +
                               std::to_string(header.size()) + " columns; is it a naowalk walk log of " +
                               model.source + "?)");
    return it->second;
  };
  const size_t t_col = find("t"), phase_col = find("phase");
  std::vector<std::pair<std::string, size_t>> numeric;
  for (const char* name : kNumericColumns) numeric.emplace_back(name, find(name));
  std::vector<size_t> q_cols;
  for (int j : model.actuated_joints) q_cols.push_back(find("q_" + model.joints[j].name));

  std::vector<LogRow> rows;
  for (int number = 2; std::getline(in, line); ++number) {
    const std::vector<std::string> fields = SplitCsv(line);
    auto where = [&](size_t col) {
      return path + ":" + std::to_string(number) + ": column " + std::to_string(col + 1) + " (" + header[col] + ")";
    };
    if (fields.size() != header.size())
      throw std::runtime_error(path + ":" + std::to_string(number) + ": expected " + std::to_string(header.size()) +
                               " comma-separated values as in the header, got " + std::to_string(fields.size()));
    auto number_at = [&](size_t col) {
      const std::string& text = fields[col];
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(text.c_str(), &end);
      if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v))
        throw std::runtime_error(where(col) + ": expected a finite number, got " + common::QuoteInput(text));
      return v;
    };
    LogRow row;
    row.line = number;
    row.t = number_at(t_col);
    if (!rows.empty() && !(row.t > rows.back().t))
      throw std::runtime_error(where(t_col) + ": expected a time after " + FormatDouble(rows.back().t) + " s, got " +
                               fields[t_col]);
    row.phase = fields[phase_col];
    for (const auto& [name, col] : numeric) row.value[name] = number_at(col);
    const double support = row.value["support"];
    if (support != -1.0 && support != 0.0 && support != 1.0)
      throw std::runtime_error(where(column["support"]) + ": expected -1 (none), 0 (left) or 1 (right), got " +
                               fields[column["support"]]);
    const double norm = std::sqrt(row.value["torso_qw"] * row.value["torso_qw"] + row.value["torso_qx"] * row.value["torso_qx"] +
                                  row.value["torso_qy"] * row.value["torso_qy"] + row.value["torso_qz"] * row.value["torso_qz"]);
    if (std::abs(norm - 1.0) > kQuaternionNormTolerance)
      throw std::runtime_error(where(column["torso_qw"]) + ": expected a unit torso quaternion (qw..qz), got norm " +
                               FormatDouble(norm));
    for (size_t col : q_cols) row.q.push_back(number_at(col));
    rows.push_back(std::move(row));
  }
  if (rows.empty()) throw std::runtime_error(path + ":2: expected at least one row after the header, got none");
  return rows;
}

Eigen::Isometry3d TorsoPose(const LogRow& row) {
  const auto& v = row.value;
  Eigen::Isometry3d T_WT = Eigen::Isometry3d::Identity();
  T_WT.linear() = Eigen::Quaterniond(v.at("torso_qw"), v.at("torso_qx"), v.at("torso_qy"), v.at("torso_qz"))
                      .normalized()
                      .toRotationMatrix();
  T_WT.translation() = Eigen::Vector3d(v.at("torso_x"), v.at("torso_y"), v.at("torso_z"));
  return T_WT;
}

// The scene of log row `i`: the robot, and the overlays of "naowalk walk --video" that the log
// holds (its footholds are the current feet; the next planned foothold is not logged).
sim::SceneSnapshot FrameScene(const sim::RobotModel& model, const std::vector<LogRow>& rows, size_t i) {
  // Start frame: the first row's torso position and yaw, in which the walk logs its plan.
  const Eigen::Isometry3d T_W0 = TorsoPose(rows.front());
  const double start_yaw = std::atan2(T_W0.linear()(1, 0), T_W0.linear()(0, 0));
  const Eigen::Isometry3d T_WS = Eigen::Translation3d(T_W0.translation().x(), T_W0.translation().y(), 0.0) *
                                 Eigen::AngleAxisd(start_yaw, Eigen::Vector3d::UnitZ());
  auto to_field = [&](double x, double y, double z) {
    const Eigen::Vector3d p_W = T_WS * Eigen::Vector3d(x, y, z);
    return std::array<double, 3>{p_W.x(), p_W.y(), p_W.z()};
  };

  const LogRow& row = rows[i];
  sim::SceneSnapshot scene = sim::SceneFromPose(model, TorsoPose(row), row.q, row.t);
  sim::SceneOverlay& o = scene.overlay;
  const auto& v = row.value;
  for (const char* foot : {"lfoot", "rfoot"}) {
    const std::string f = foot;
    const auto p = to_field(v.at(f + "_x"), v.at(f + "_y"), 0.0);
    o.planned_footholds.push_back({p[0], p[1], v.at(f + "_yaw") + start_yaw});
  }
  for (size_t k = i + 1 > kTraceRows ? i + 1 - kTraceRows : 0; k <= i; ++k) {
    const auto& w = rows[k].value;
    o.com_trace.push_back(to_field(w.at("com_true_x"), w.at("com_true_y"), 0.002));
    o.zmp_trace.push_back(to_field(w.at("zmp_meas_x"), w.at("zmp_meas_y"), 0.002));
  }
  o.support_foot = static_cast<int>(v.at("support"));
  if (o.support_foot >= 0) {
    const std::string f = o.support_foot == 0 ? "lfoot" : "rfoot";
    o.support_foot_p_W = to_field(v.at(f + "_x"), v.at(f + "_y"), 0.001);
  }
  o.phase = row.phase;
  // Forward speed: world-x torso velocity by the difference to the neighbouring row.
  if (rows.size() > 1) {
    const size_t a = i > 0 ? i - 1 : 0, b = i > 0 ? i : 1;
    o.speed_x_mps = (rows[b].value.at("torso_x") - rows[a].value.at("torso_x")) / (rows[b].t - rows[a].t);
  }
  return scene;
}

// The row whose time is nearest to t_s (rows are in increasing time).
size_t NearestRow(const std::vector<LogRow>& rows, double t_s) {
  const auto after = std::lower_bound(rows.begin(), rows.end(), t_s,
                                      [](const LogRow& row, double t) { return row.t < t; });
  if (after == rows.begin()) return 0;
  const size_t i = static_cast<size_t>(after - rows.begin());
  if (after == rows.end() || t_s - rows[i - 1].t <= after->t - t_s) return i - 1;
  return i;
}

}  // namespace
#endif

const CommandHelp kRenderHelp = {
    "render", "--log RUN.csv (--video OUT.mp4 | --frame T OUT.png) [options]",
    "Draws a \"naowalk walk --log\" run as a video or a still frame, without simulating.",
    "  --log RUN.csv      the log to draw\n"
    "  --video OUT.mp4    write a video\n"
    "  --frame T OUT.png  write the frame nearest log time T s\n"
    "  --fps F            video frames per second, 1 to 50 (default 25)\n"
    "  --size WxH         image size in pixels (default 640x480)\n"
    "  --camera MODE      follow, side or fixed (default follow)\n"
    "  --urdf F           robot model of the log (default models/nao_type0.urdf)\n"
    "  --robot-type N     models/nao_type<N>.urdf, N in 0..4\n"
    "  --quiet            no progress on standard error\n"};

int RunRender(const Words& words) {
  const common::CliArgs a("render", words, {"log", "video", "frame", "fps", "size", "camera", "urdf", "robot-type"},
                          {"quiet"});
  if (!a.Has("log")) a.Fail("log", "a CSV log from \"naowalk walk --log\"", "nothing");
  if (a.Has("video") == a.Has("frame"))
    a.Fail("video", "either --video OUT.mp4 or --frame T OUT.png", a.Has("video") ? "both" : "neither");
  std::string out_path = a.String("video", "");
  if (a.Has("frame")) {
    if (a.positional().size() != 1) a.Fail("frame", "a time and a PNG path (--frame T OUT.png)", "no path");
    out_path = a.positional()[0];
  } else if (!a.positional().empty()) {
    a.Fail("video", "no positional arguments", common::QuoteInput(a.positional()[0]));
  }
  if (a.Has("urdf") && a.Has("robot-type")) a.Fail("urdf", "either --urdf or --robot-type", "both");
  const double fps = a.Number("fps", 25.0, 1.0, 50.0);
  const double frame_time_s = a.Number("frame", 0.0, 0.0, 1e6);
  const std::string urdf =
      a.Has("urdf") ? a.String("urdf", "") : DefaultModelPath(static_cast<int>(a.Integer("robot-type", 0, 0, 4)));
#ifndef NAOWALK_HAVE_RENDER
  (void)fps;
  (void)frame_time_s;
  throw std::runtime_error("this naowalk was built without the renderer: install OSMesa and libpng "
                           "(Debian libosmesa6-dev libpng-dev) and rebuild to render " + out_path);
#else
  render::RenderOptions options;
  const auto size = render::ParseImageSize(a.String("size", "640x480"));
  options.width = size.first;
  options.height = size.second;
  options.camera = render::ParseCameraMode(a.String("camera", "follow"));
  common::CheckDirectoryWritable(common::DirectoryOf(out_path));

  const sim::RobotModel model = sim::LoadRobotModel(urdf);
  const std::string log_path = a.String("log", "");
  const std::vector<LogRow> rows = ReadLog(log_path, model);
  render::Renderer renderer(options);
  const double t_first = rows.front().t, t_last = rows.back().t;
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
    s.Add("frame_time_s", rows[i].t);
  } else {
    // Frame k shows the row nearest t_first + k / fps, up to the last row. Progress every 25
    // frames on a terminal, one line per second of video in a log.
    const long frames = 1 + static_cast<long>(std::floor((t_last - t_first) * fps + 1e-6));
    const long progress_every = progress.terminal() ? 25 : std::max(1L, std::lround(fps));
    render::VideoWriter writer(out_path, options.width, options.height, fps);
    for (long k = 0; k < frames; ++k) {
      const size_t i = NearestRow(rows, t_first + static_cast<double>(k) / fps);
      writer.AddFrame(renderer.Render(FrameScene(model, rows, i)));
      if ((k + 1) % progress_every == 0) progress.Update("[render] frame %ld/%ld  t=%5.2f s", k + 1, frames, rows[i].t);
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
