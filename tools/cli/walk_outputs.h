// The optional outputs of "naowalk walk" (and of "naowalk agent", which takes --log and --json
// only): per-tick run log (tools/loop/run_log.h), golden run record/check, video and still
// frame, and the effective configuration beside them. All files are written atomically.
#pragma once

#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sim/world.h"
#include "tools/common/command_line.h"
#include "tools/common/progress.h"
#include "tools/common/summary.h"
#include "tools/loop/closed_loop.h"
#include "tools/loop/golden_run.h"
#include "tools/loop/noise_file.h"
#include "tools/loop/policy_record.h"
#include "tools/loop/run_log.h"
#include "tools/loop/walk_params_file.h"

namespace naowalk::cli {

// Declares --log and --json and, unless for the agent, --golden, --check, --tolerance,
// --video, --fps, --size, --camera and --frame.
void AddWalkOutputOptions(common::CommandLine& c, bool agent);

class WalkOutputs {
 public:
  // Reads the options of AddWalkOutputOptions but --json, checks every output directory and
  // reads the --check file before the run starts.
  WalkOutputs(const common::CommandLine& args, const sim::RobotModel& model, double seconds);
  ~WalkOutputs();

  // Writes <first output>.config.yaml: seed, scenario, the seconds run, the controller and its
  // policy (loop::PolicyKeys), walk params, world and noise.
  void WriteEffectiveConfig(const loop::Scenario& scenario, double seconds, const std::string& controller,
                            const walk::WalkParams& params, const sim::WorldConfig& world,
                            const loop::NoiseConfig& noise, uint64_t seed,
                            const std::optional<loop::PolicyRecord>& policy);
  void OnTick(const loop::TickView& view);
  // The on_tick of a run: OnTick, and a progress line ("[<tag> <scenario>] t=... x=... y=...
  // phase=...") ten times on a terminal, once per simulated second in a log.
  std::function<void(const loop::TickView&)> Observer(common::Progress& progress, const std::string& tag,
                                                      const std::string& scenario, double seconds);
  // Writes the files and says so on `text_out`; returns the exit status (3 if --check found a
  // difference).
  int Finish(const loop::RunSummary& summary, std::FILE* text_out);

 private:
  struct Video;
  std::string log_path_, golden_path_, check_path_, frame_path_, video_path_;
  double tolerance_ = 0.0;
  double frame_time_s_ = -1.0;
  std::string log_;
  std::vector<loop::GoldenRun::Row> trajectory_;
  loop::GoldenRun golden_;  // the --check file, read before the run
  loop::RunLogRecorder recorder_;
  loop::RunLogWindow window_;  // the rows the video's overlay needs
  const sim::RobotModel* model_;
  std::unique_ptr<Video> video_;
};

}  // namespace naowalk::cli
