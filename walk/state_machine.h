#pragma once
// Walk-engine state machine of the paper (section "Walk Engine"): Idle -> Initialize ->
// SingleSupport <-> DoubleSupport, each state with a duration and a timer. T_ds = 0 means
// DoubleSupport lasts zero ticks (SingleSupport is followed directly by the next
// SingleSupport). A stop ends with a closing step, after which the machine returns to Idle.

#include <array>

namespace naowalk::walk {

enum class WalkPhase { kIdle, kInitialize, kSingleSupport, kDoubleSupport };
const char* ToString(WalkPhase phase);

// Why a transition fires.
enum class WalkTrigger {
  kWalkCommand,      // Idle -> Initialize: a walk command arrived
  kStopCommand,      // Initialize -> Idle: stop before the first step
  kInitTimer,        // Initialize -> SingleSupport: t >= T_init
  kSsTimer,          // SingleSupport -> DoubleSupport (T_ds > 0): t >= T_ss
  kSsTimerNoDs,      // SingleSupport -> SingleSupport (T_ds = 0): t >= T_ss, next step
  kDsTimer,          // DoubleSupport -> SingleSupport: t >= T_ss + T_ds, next step
  kClosingStepDone,  // SingleSupport (T_ds = 0) or DoubleSupport -> Idle after the closing step
};

struct WalkTransition {
  WalkPhase from;
  WalkTrigger trigger;
  WalkPhase to;
};

// The complete transition table; NextPhase never takes a transition outside it.
const std::array<WalkTransition, 8>& WalkTransitionTable();

struct PhaseDurations {
  double t_init_s = 0.4;
  double t_ss_s = 0.25;
  double t_ds_s = 0.0;
};

// What the timers and the command say this tick.
struct PhaseInputs {
  bool walk_requested = false;  // command.walk
  bool closing_step = false;    // the current step is the closing step of a stop
};

// Result of one tick of the machine.
struct PhaseUpdate {
  WalkPhase phase = WalkPhase::kIdle;
  double phase_time_s = 0.0;  // time in Initialize, or since the start of the current step
  bool transitioned = false;
  WalkTrigger trigger = WalkTrigger::kWalkCommand;  // valid when transitioned
  bool step_started = false;                        // a new step (SingleSupport from t = 0) begins this tick
};

// Timer-driven machine. Step time runs over SingleSupport and DoubleSupport of one step
// (0 <= t < T_ss + T_ds); leftover time at a transition carries into the next phase so the
// average period is exact.
class WalkStateMachine {
 public:
  explicit WalkStateMachine(const PhaseDurations& durations);

  // Advances by dt_s (s) and applies at most one transition.
  PhaseUpdate Advance(double dt_s, const PhaseInputs& inputs);
  void Reset();

  WalkPhase phase() const { return phase_; }
  double phase_time_s() const { return time_s_; }

 private:
  PhaseDurations d_;
  WalkPhase phase_ = WalkPhase::kIdle;
  double time_s_ = 0.0;
};

}  // namespace naowalk::walk
