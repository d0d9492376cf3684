#include "tools/common/progress.h"

#include <cmath>

#include <unistd.h>

#include <cstdarg>

namespace naowalk::common {

std::string FormatDuration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = std::lround(s);
  char buf[32];
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  else
    std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  return buf;
}

Progress::Progress(bool quiet) : Progress(stderr, isatty(STDERR_FILENO) == 1, quiet) {}

Progress::Progress(std::FILE* out, bool terminal, bool quiet) : out_(out), terminal_(terminal), quiet_(quiet) {}

Progress::~Progress() { Finish(); }

void Progress::Update(const char* format, ...) {
  if (quiet_) return;
  if (terminal_) std::fputc('\r', out_);
  va_list args;
  va_start(args, format);
  std::vfprintf(out_, format, args);
  va_end(args);
  if (!terminal_) std::fputc('\n', out_);
  open_line_ = terminal_;
  std::fflush(out_);
}

void Progress::Finish() {
  if (!open_line_) return;
  std::fputc('\n', out_);
  std::fflush(out_);
  open_line_ = false;
}

}  // namespace naowalk::common
