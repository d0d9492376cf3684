// Progress reports on standard error that read well both on a terminal and in a log. On a
// terminal each update rewrites the line in place ("\r"); when standard error is a file or a
// pipe (a log, CI output) each update is a line of its own, so callers report less often then
// (see terminal()). A quiet Progress prints nothing.
#pragma once

#include <cstdio>
#include <string>

namespace naowalk::common {

// A duration for progress lines and ETAs: "4m07s", "1h12m"; "?" if negative or not finite.
std::string FormatDuration(double seconds);

class Progress {
 public:
  // Reports on standard error, rewriting in place if it is a terminal (isatty(2)).
  explicit Progress(bool quiet);
  // Reports on `out`, which is taken to be a terminal or not as told.
  Progress(std::FILE* out, bool terminal, bool quiet);
  // Finish().
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  bool quiet() const { return quiet_; }
  bool terminal() const { return terminal_; }
  // One update, printf-style, without a trailing newline. Prints without allocating, so it
  // may run inside the control tick.
  void Update(const char* format, ...) __attribute__((format(printf, 2, 3)));
  // Ends a line rewritten in place with a newline; nothing otherwise. Later updates start a
  // new line.
  void Finish();

 private:
  std::FILE* out_;
  bool terminal_;
  bool quiet_;
  bool open_line_ = false;  // a rewritten line awaits its newline
};

}  // namespace naowalk::common
