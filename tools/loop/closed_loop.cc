#include "tools/loop/closed_loop.h"

namespace naowalk::loop {

ClosedLoop::ClosedLoop(std::shared_ptr<const sim::RobotModel> model, const sim::WorldConfig& config)
    : model_(model), backend_(std::make_unique<WorldBackend>(std::move(model), config)) {}

ClosedLoop::ClosedLoop(std::shared_ptr<const sim::RobotModel> model, std::unique_ptr<WorldBackend> backend)
    : model_(std::move(model)), backend_(std::move(backend)) {}

RunSummary ClosedLoop::Run(const Scenario& scenario, Controller& controller, const RunOptions& options) {
  Episode episode(*backend_, scenario, controller, *model_);
  EpisodeOptions episode_options;
  episode_options.seconds = options.seconds;
  episode_options.stop_on_fall = options.stop_on_fall;
  episode_options.settle_after_fall_s = options.settle_after_fall_s;
  episode_options.on_tick = options.on_tick;
  return episode.Run(options.seed, episode_options);
}

}  // namespace naowalk::loop
