// ODE's error plumbing: its error and debug (assertion) handlers throw an OdeFailure instead of
// aborting the process; its messages are counted, never printed (Step() never prints).
#include <cstdarg>
#include <cstdio>
#include <mutex>
#include <vector>

#include "sim/world_internal.h"

namespace naowalk::sim::internal {
namespace {

[[noreturn]] void ThrowOdeFailure(int errnum, const char* msg, va_list ap) {
  OdeFailure failure{};
  int n = std::snprintf(failure.message, sizeof(failure.message), "ODE error %d: ", errnum);
  if (n < 0) n = 0;
  std::vsnprintf(failure.message + n, sizeof(failure.message) - static_cast<size_t>(n), msg, ap);
  throw failure;
}

thread_local int ode_warning_count = 0;
void CountOdeMessage(int, const char*, va_list) { ++ode_warning_count; }

}  // namespace

void InitOdeOnce() {
  static std::once_flag once;
  std::call_once(once, [] {
    dInitODE2(0);
    dSetErrorHandler(&ThrowOdeFailure);
    dSetDebugHandler(&ThrowOdeFailure);
    dSetMessageHandler(&CountOdeMessage);
  });
  thread_local bool thread_ready = false;
  if (!thread_ready) {
    dAllocateODEDataForThread(dAllocateMaskAll);
    thread_ready = true;
  }
}

// An ODE failure thrown out of a threaded step leaves that step's jobs in the threading
// object's job list, and freeing it then fails an ODE assertion inside a destructor (which
// would terminate the process). Such objects are kept, reachable, until the process exits:
// a few hundred bytes per world that died of an ODE error.
void KeepUntilExit(dThreadingImplementationID threading) {
  static std::mutex mutex;
  static auto* kept = new std::vector<dThreadingImplementationID>();
  const std::lock_guard<std::mutex> lock(mutex);
  kept->push_back(threading);
}

}  // namespace naowalk::sim::internal
