#include "walk/state_machine.h"

#include <gtest/gtest.h>

#include <vector>

#include "walk/lipm.h"

namespace naowalk::walk {
namespace {

bool InTable(const PhaseUpdate& u, WalkPhase from) {
  for (const WalkTransition& t : WalkTransitionTable()) {
    if (t.from == from && t.trigger == u.trigger && t.to == u.phase) return true;
  }
  return false;
}

// Runs the machine and checks every transition against the table; returns the phase trace.
std::vector<WalkPhase> RunMachine(WalkStateMachine& m, int ticks, bool walk, bool closing) {
  std::vector<WalkPhase> trace;
  for (int k = 0; k < ticks; ++k) {
    const WalkPhase before = m.phase();
    const PhaseUpdate u = m.Advance(kTickS, PhaseInputs{walk, closing});
    if (u.transitioned) {
      EXPECT_TRUE(InTable(u, before)) << ToString(before) << " -> " << ToString(u.phase);
    } else {
      EXPECT_EQ(u.phase, before);
    }
    trace.push_back(u.phase);
  }
  return trace;
}

TEST(WalkStateMachine, FollowsTableWithDoubleSupport) {
  WalkStateMachine m(PhaseDurations{0.1, 0.2, 0.06});
  EXPECT_EQ(RunMachine(m, 10, false, false).back(), WalkPhase::kIdle);
  const std::vector<WalkPhase> trace = RunMachine(m, 1 + 5 + 10 + 3, true, false);
  // Idle -> Initialize on the command; 5 ticks of Initialize; then 10 SS ticks, 3 DS ticks.
  EXPECT_EQ(trace[0], WalkPhase::kInitialize);
  EXPECT_EQ(trace[5], WalkPhase::kSingleSupport);
  EXPECT_EQ(trace[14], WalkPhase::kSingleSupport);
  EXPECT_EQ(trace[15], WalkPhase::kDoubleSupport);
  EXPECT_EQ(trace[17], WalkPhase::kDoubleSupport);
  EXPECT_EQ(trace[18], WalkPhase::kSingleSupport);
  // The closing step ends in Idle from double support.
  const std::vector<WalkPhase> stop = RunMachine(m, 30, false, true);
  EXPECT_EQ(stop.back(), WalkPhase::kIdle);
}

TEST(WalkStateMachine, ZeroDoubleSupportNeverEntersIt) {
  WalkStateMachine m(PhaseDurations{0.1, 0.2, 0.0});
  int new_steps = 0;
  for (int k = 0; k < 200; ++k) {
    const WalkPhase before = m.phase();
    const PhaseUpdate u = m.Advance(kTickS, PhaseInputs{true, false});
    EXPECT_NE(u.phase, WalkPhase::kDoubleSupport);
    if (u.transitioned) {
      EXPECT_TRUE(InTable(u, before));
    }
    new_steps += u.step_started;
  }
  // 0.02 s after the command, 0.1 s of Initialize, then one step every 0.2 s.
  EXPECT_EQ(new_steps, 1 + static_cast<int>((200 * kTickS - 0.12) / 0.2 + 1e-9));
  const PhaseUpdate last = [&] {
    PhaseUpdate u;
    for (int k = 0; k < 20 && m.phase() != WalkPhase::kIdle; ++k) {
      u = m.Advance(kTickS, PhaseInputs{false, true});
    }
    return u;
  }();
  EXPECT_EQ(last.phase, WalkPhase::kIdle);
  EXPECT_EQ(last.trigger, WalkTrigger::kClosingStepDone);
}

TEST(WalkStateMachine, StopDuringInitializeReturnsToIdle) {
  WalkStateMachine m(PhaseDurations{0.4, 0.2, 0.0});
  RunMachine(m, 3, true, false);
  EXPECT_EQ(m.phase(), WalkPhase::kInitialize);
  const PhaseUpdate u = m.Advance(kTickS, PhaseInputs{false, false});
  EXPECT_EQ(u.phase, WalkPhase::kIdle);
  EXPECT_EQ(u.trigger, WalkTrigger::kStopCommand);
}

TEST(WalkStateMachine, TableCoversEveryState) {
  for (WalkPhase p : {WalkPhase::kIdle, WalkPhase::kInitialize, WalkPhase::kSingleSupport, WalkPhase::kDoubleSupport}) {
    bool out = false, in = false;
    for (const WalkTransition& t : WalkTransitionTable()) {
      out = out || t.from == p;
      in = in || t.to == p;
    }
    EXPECT_TRUE(out && in) << ToString(p);
  }
}

}  // namespace
}  // namespace naowalk::walk
