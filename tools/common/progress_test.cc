// Progress: rewritten in place on a terminal, one line per update in a log, nothing when quiet.
#include "tools/common/progress.h"

#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>

#include <cstdio>
#include <string>

namespace naowalk::common {
namespace {

// Everything the reports of `body` wrote, for a terminal or a log.
template <typename Body>
std::string Captured(bool terminal, bool quiet, Body body) {
  std::FILE* f = std::tmpfile();
  EXPECT_NE(f, nullptr);
  {
    Progress progress(f, terminal, quiet);
    body(progress);
  }
  std::rewind(f);
  std::string text;
  for (int c; (c = std::fgetc(f)) != EOF;) text += static_cast<char>(c);
  std::fclose(f);
  return text;
}

void ThreeUpdates(Progress& p) {
  for (int i = 1; i <= 3; ++i) p.Update("[walk] t=%d s", i);
}

TEST(Progress, TerminalRewritesOneLineAndEndsIt) {
  EXPECT_EQ(Captured(true, false, ThreeUpdates), "\r[walk] t=1 s\r[walk] t=2 s\r[walk] t=3 s\n");
}

TEST(Progress, LogGetsOneLinePerUpdateAndNoCarriageReturn) {
  EXPECT_EQ(Captured(false, false, ThreeUpdates), "[walk] t=1 s\n[walk] t=2 s\n[walk] t=3 s\n");
}

TEST(Progress, QuietPrintsNothing) {
  EXPECT_EQ(Captured(true, true, ThreeUpdates), "");
  EXPECT_EQ(Captured(false, true, ThreeUpdates), "");
}

TEST(Progress, FinishEndsTheLineOnceAndNothingWithoutUpdates) {
  EXPECT_EQ(Captured(true, false, [](Progress&) {}), "");
  EXPECT_EQ(Captured(true, false,
                     [](Progress& p) {
                       p.Update("a");
                       p.Finish();
                       p.Finish();
                       p.Update("b");
                     }),
            "\ra\n\rb\n");
}

// The default reporter asks standard error (tests/cli_usage_test.sh checks naowalk on a
// pseudo-terminal and in a file).
TEST(Progress, DefaultReporterIsATerminalExactlyWhenStandardErrorIs) {
  EXPECT_EQ(Progress(false).terminal(), isatty(STDERR_FILENO) == 1);
}

TEST(FormatDuration, MinutesAndSecondsThenHoursAndMinutes) {
  EXPECT_EQ(FormatDuration(0.4), "0m00s");
  EXPECT_EQ(FormatDuration(247), "4m07s");
  EXPECT_EQ(FormatDuration(3599.4), "59m59s");
  EXPECT_EQ(FormatDuration(4320), "1h12m");
  EXPECT_EQ(FormatDuration(-1), "?");
  EXPECT_EQ(FormatDuration(NAN), "?");
}

}  // namespace
}  // namespace naowalk::common
