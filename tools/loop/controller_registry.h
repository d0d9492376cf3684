// Controllers by name, so that `naowalk walk --controller NAME`, `naowalk agent`, the optimiser
// and Python choose one without naming its class:
//
//   paper   the paper's walk engine (paper_controller.h) with the run's walk parameters
//   stand   holds the paper engine's stand pose: the baseline for standing and push tests
//
// A program adds its own with RegisterController (tools/example_controller/sway_controller.cc).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tools/loop/controller.h"
#include "tools/loop/mlp_policy.h"
#include "walk/walk_params.h"

namespace naowalk::loop {

// Makes a controller for a robot model and the run's walk parameters (which a controller may
// ignore). May throw std::invalid_argument (a model it cannot drive, bad parameters).
using ControllerFactory =
    std::function<std::unique_ptr<Controller>(const sim::RobotModel& model, const walk::WalkParams& params)>;

// The registered names, sorted: "paper" and "stand", then any a program added.
std::vector<std::string> ControllerNames();
// The named controller. Throws std::invalid_argument "controller: expected one of paper,
// stand, got \"x\"" for an unknown name.
std::unique_ptr<Controller> MakeController(const std::string& name, const sim::RobotModel& model,
                                           const walk::WalkParams& params);
// The player of a policy's task (residual tasks: residual_policy_controller.h; run: run_task.h),
// or the named controller alone for a null policy. Each task's player starts from the paper
// engine's stand, so any name but "paper" throws std::invalid_argument. A policy is read-only
// while it plays (each controller has its own workspace), so controllers on different threads
// may share one.
std::unique_ptr<Controller> MakeController(const std::string& name, const sim::RobotModel& model,
                                           const walk::WalkParams& params,
                                           const std::shared_ptr<const MlpPolicy>& policy);
// Adds (or replaces) a name. Not thread-safe: register before running.
void RegisterController(const std::string& name, ControllerFactory factory);

}  // namespace naowalk::loop
