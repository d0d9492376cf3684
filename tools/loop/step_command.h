// What a scenario commands a controller each tick (Scenario::CommandAt, Controller::Tick): the
// loop's own type, so that a controller other than the paper's needs nothing of walk/.
#pragma once

namespace naowalk::loop {

// Walk or stand, and the step: the body displacement per step in the robot frame, x forward
// (m), y left (m), theta counter-clockwise (rad). A controller that does not step reads it as
// it likes (e.g. divided by its step period, a velocity); the paper's engine takes it at each
// step start and clamps it to its step limits.
struct StepCommand {
  bool walk = false;
  double step_x_m = 0.0, step_y_m = 0.0, step_theta_rad = 0.0;
};

}  // namespace naowalk::loop
