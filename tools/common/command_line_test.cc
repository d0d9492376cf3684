#include "tools/common/command_line.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace naowalk::common {
namespace {

CommandLine Example() {
  CommandLine c("demo", "--scenario NAME [options]", "Demonstrates the parser.");
  c.AddText("scenario", "NAME", "a scenario\nsecond line")
      .Required("a scenario name")
      .AddNumber("seconds", "S", "time in s", 0.02, 3600.0)
      .AddInteger("seed", "N", "seed", 0, 1LL << 62)
      .AddChoice("timing", "T", "simspark or ideal", {"simspark", "ideal"})
      .AddText("golden", "F", "record")
      .AddText("check", "F", "compare")
      .Exclusive("golden", "check")
      .AddNumberAndPath("frame", "T OUT.png", "a still", 0.0, 10.0)
      .AddText("log", "OUT.csv", "log")
      .AddFlag("quiet", "no progress");
  return c;
}

// The one-line message of a command line that must fail.
std::string Error(const std::vector<std::string>& args) {
  CommandLine c = Example();
  try {
    c.Parse(args);
  } catch (const UsageError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no UsageError";
  return "";
}

TEST(CommandLine, ReadsEveryKindOfValue) {
  CommandLine c = Example();
  c.Parse({"--scenario", "forward", "--seconds", "2.5", "--seed=7", "--timing", "ideal", "--frame", "1", "f.png",
           "--quiet"});
  EXPECT_EQ(c.String("scenario", ""), "forward");
  EXPECT_EQ(c.Number("seconds", 0.0), 2.5);
  EXPECT_EQ(c.Integer("seed", 1), 7);
  EXPECT_EQ(c.String("timing", ""), "ideal");
  EXPECT_EQ(c.Number("frame", -1.0), 1.0);
  EXPECT_EQ(c.Path("frame"), "f.png");
  EXPECT_TRUE(c.Flag("quiet"));
  EXPECT_FALSE(c.Has("golden"));
  EXPECT_EQ(c.String("log", "fallback"), "fallback");
  EXPECT_TRUE(c.Declares("log"));
  EXPECT_FALSE(c.Declares("speed"));
  EXPECT_THROW(c.Has("speed"), std::logic_error);  // a bug in the command, not bad input
}

TEST(CommandLine, AValueSpelledLikeHelpIsAValue) {
  CommandLine c = Example();
  c.Parse({"--scenario", "s", "--log", "-h"});
  EXPECT_EQ(c.String("log", ""), "-h");
}

TEST(CommandLine, HelpWinsOverEveryError) {
  for (const std::vector<std::string>& args : {std::vector<std::string>{"--help"},
                                               {"-h"},
                                               {"--no-such-option", "-h"},
                                               {"--seed", "3", "--help"},
                                               {"--seed", "abc", "--help"},
                                               {"--golden", "a", "--check", "b", "-h"},
                                               {"-h", "--seconds"}}) {
    CommandLine c = Example();
    EXPECT_THROW(c.Parse(args), HelpRequested) << args.front();
  }
}

TEST(CommandLine, HelpListsEveryOptionInOrderWithContinuationLinesIndented) {
  const std::string help = Example().Help();
  EXPECT_EQ(help.rfind("usage: naowalk demo --scenario NAME [options]\nDemonstrates the parser.\n\noptions:\n", 0), 0u)
      << help;
  EXPECT_NE(help.find("  --scenario NAME    a scenario\n                     second line\n"), std::string::npos)
      << help;
  EXPECT_NE(help.find("  --frame T OUT.png  a still\n"), std::string::npos) << help;
  EXPECT_NE(help.find("  --quiet            no progress\n  --help, -h         this help\n"), std::string::npos) << help;
  EXPECT_LT(help.find("--seconds"), help.find("--seed"));
}

TEST(CommandLine, EachProblemIsOneLineNamingTheOptionWhatWasExpectedAndWhatWasFound) {
  const std::string s = "naowalk demo: ";
  EXPECT_EQ(Error({}), s + "--scenario: expected a scenario name, got nothing");
  EXPECT_EQ(Error({"--scenario", "x", "--speed", "3"}),
            s + "expected one of the options --scenario --seconds --seed --timing --golden --check --frame --log "
                "--quiet, got unknown option \"--speed\"");
  // An unknown option is reported before a missing required one.
  EXPECT_EQ(Error({"--speed", "3"}).find(s + "expected one of the options --scenario"), 0u);
  EXPECT_EQ(Error({"--scenario", "x", "stray"}).find(s + "expected one of the options"), 0u);
  EXPECT_NE(Error({"--scenario", "x", "stray"}).find("got \"stray\", which no option takes"), std::string::npos);
  EXPECT_EQ(Error({"--scenario", "x", "--seconds"}),
            s + "--seconds: expected a value, got the end of the command line");
  EXPECT_EQ(Error({"--scenario", "x", "--seconds", "abc"}),
            s + "--seconds: expected a number in [0.02, 3600], got \"abc\"");
  EXPECT_EQ(Error({"--scenario", "x", "--seconds", "1e12"}),
            s + "--seconds: expected a number in [0.02, 3600], got \"1e12\"");
  EXPECT_EQ(Error({"--scenario", "x", "--seconds", "nan"}),
            s + "--seconds: expected a number in [0.02, 3600], got \"nan\"");
  EXPECT_EQ(Error({"--scenario", "x", "--seed", "1.5"}),
            s + "--seed: expected an integer in [0, 4611686018427387904], got \"1.5\"");
  EXPECT_EQ(Error({"--scenario", "x", "--timing", "fast"}),
            s + "--timing: expected one of simspark, ideal, got \"fast\"");
  EXPECT_EQ(Error({"--scenario", ""}), s + "--scenario: expected a non-empty value, got an empty string");
  EXPECT_EQ(Error({"--scenario", "x", "--seed", "1", "--seed", "2"}),
            s + "--seed: expected the option once, got it 2 times");
  EXPECT_EQ(Error({"--scenario", "x", "--golden", "a", "--check", "b"}),
            s + "--golden: expected either --golden or --check, got both");
  EXPECT_EQ(Error({"--scenario", "x", "--frame", "11", "f.png"}),
            s + "--frame: expected a number in [0, 10], got \"11\"");
  EXPECT_EQ(Error({"--scenario", "x", "--frame", "1"}),
            s + "--frame: expected 2 values (T OUT.png), got 1 before the end of the command line");
  EXPECT_EQ(Error({"--scenario", "x", "--quiet=yes"}), s + "--quiet: expected no value, got one");
}

TEST(CommandLine, FailNamesTheCommandAndTheOption) {
  CommandLine c = Example();
  c.Parse({"--scenario", "x"});
  try {
    c.Fail("frame", "a time in the run", "12");
    FAIL() << "no UsageError";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "naowalk demo: --frame: expected a time in the run, got 12");
  }
}

}  // namespace
}  // namespace naowalk::common
