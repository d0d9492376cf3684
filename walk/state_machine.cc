#include "walk/state_machine.h"

#include <algorithm>

namespace naowalk::walk {
namespace {

// Timers fire when within this of their deadline (ticks are multiples of 0.02 s in floating
// point).
constexpr double kTimerEpsilonS = 1e-9;

}  // namespace

const char* ToString(WalkPhase phase) {
  switch (phase) {
    case WalkPhase::kIdle: return "Idle";
    case WalkPhase::kInitialize: return "Initialize";
    case WalkPhase::kSingleSupport: return "SingleSupport";
    case WalkPhase::kDoubleSupport: return "DoubleSupport";
  }
  return "Unknown";
}

const std::array<WalkTransition, 8>& WalkTransitionTable() {
  using P = WalkPhase;
  using T = WalkTrigger;
  static const std::array<WalkTransition, 8> table = {{
      {P::kIdle, T::kWalkCommand, P::kInitialize},
      {P::kInitialize, T::kStopCommand, P::kIdle},
      {P::kInitialize, T::kInitTimer, P::kSingleSupport},
      {P::kSingleSupport, T::kSsTimer, P::kDoubleSupport},
      {P::kSingleSupport, T::kSsTimerNoDs, P::kSingleSupport},
      {P::kSingleSupport, T::kClosingStepDone, P::kIdle},
      {P::kDoubleSupport, T::kDsTimer, P::kSingleSupport},
      {P::kDoubleSupport, T::kClosingStepDone, P::kIdle},
  }};
  return table;
}

WalkStateMachine::WalkStateMachine(const PhaseDurations& durations) : d_(durations) {}

void WalkStateMachine::Reset() {
  phase_ = WalkPhase::kIdle;
  time_s_ = 0.0;
}

PhaseUpdate WalkStateMachine::Advance(double dt_s, const PhaseInputs& in) {
  PhaseUpdate u;
  const auto go = [&](WalkTrigger trigger, WalkPhase to, double carry) {
    u.transitioned = true;
    u.trigger = trigger;
    phase_ = to;
    time_s_ = carry;
  };
  const double t_step = d_.t_ss_s + d_.t_ds_s;
  switch (phase_) {
    case WalkPhase::kIdle:
      if (in.walk_requested) go(WalkTrigger::kWalkCommand, WalkPhase::kInitialize, 0.0);
      break;
    case WalkPhase::kInitialize:
      time_s_ += dt_s;
      if (!in.walk_requested) {
        go(WalkTrigger::kStopCommand, WalkPhase::kIdle, 0.0);
      } else if (time_s_ >= d_.t_init_s - kTimerEpsilonS) {
        go(WalkTrigger::kInitTimer, WalkPhase::kSingleSupport, 0.0);
        u.step_started = true;
      }
      break;
    case WalkPhase::kSingleSupport:
      time_s_ += dt_s;
      if (time_s_ >= d_.t_ss_s - kTimerEpsilonS) {
        if (d_.t_ds_s > 0.0) {
          go(WalkTrigger::kSsTimer, WalkPhase::kDoubleSupport, time_s_);
        } else if (in.closing_step) {
          go(WalkTrigger::kClosingStepDone, WalkPhase::kIdle, 0.0);
        } else {
          go(WalkTrigger::kSsTimerNoDs, WalkPhase::kSingleSupport, std::max(0.0, time_s_ - t_step));
          u.step_started = true;
        }
      }
      break;
    case WalkPhase::kDoubleSupport:
      time_s_ += dt_s;
      if (time_s_ >= t_step - kTimerEpsilonS) {
        if (in.closing_step) {
          go(WalkTrigger::kClosingStepDone, WalkPhase::kIdle, 0.0);
        } else {
          go(WalkTrigger::kDsTimer, WalkPhase::kSingleSupport, std::max(0.0, time_s_ - t_step));
          u.step_started = true;
        }
      }
      break;
  }
  u.phase = phase_;
  u.phase_time_s = time_s_;
  return u;
}

}  // namespace naowalk::walk
