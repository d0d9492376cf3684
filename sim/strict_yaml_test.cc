// Strict YAML messages quote at most one line or 80 bytes of the input, so a wrong file given
// as a config (naowalk walk --params /etc/passwd) does not end up in the message whole.
#include "sim/strict_yaml.h"

#include <gtest/gtest.h>

#include <string>

#include "sim/world_config.h"

namespace naowalk::sim {
namespace {

// The message of the ConfigError `f` throws.
template <typename F>
std::string Message(F f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no ConfigError";
}

TEST(StrictYaml, AWholeFileReadAsOneScalarIsQuotedAsAnExcerpt) {
  std::string passwd, folded;  // YAML reads the lines as one scalar, folded with spaces
  for (int i = 0; i < 100; ++i) {
    const std::string line = "user" + std::to_string(i) + ":x:1000:1000::/home/u:/bin/sh";
    passwd += line + "\n";
    folded += (i ? " " : "") + line;
  }
  EXPECT_EQ(Message([&] { YamlReader(ParseYamlText(passwd, "passwd"), "passwd", ""); }),
            "passwd: top level: expected a mapping of keys, got \"" + folded.substr(0, 80) + "...\"");
}

TEST(StrictYaml, AMultiLineValueIsQuotedByItsFirstLine) {
  YamlReader r(ParseYamlText("step_s: |\n  first line\n  second line\n", "f.yaml"), "f.yaml", "");
  double step_s = 0.02;
  EXPECT_EQ(Message([&] { r.Read("step_s", step_s, 0.0, 1.0, "s"); }),
            "f.yaml: step_s: expected a number in [0, 1] s, got \"first line...\"");
}

TEST(StrictYaml, AnUnknownLongKeyIsQuotedAsAnExcerpt) {
  const std::string key(200, 'k');
  YamlReader r(ParseYamlText(key + ": 1\n", "f.yaml"), "f.yaml", "");
  const std::string message = Message([&] { r.RejectUnknownKeys(); });
  EXPECT_NE(message.find("got unknown key \"" + std::string(80, 'k') + "...\""), std::string::npos) << message;
}

TEST(StrictYaml, AnUnknownKeyNamesTheNearestKnownKeyFirst) {
  YamlReader r(ParseYamlText("stp_x_m: 0.05\n", "p.yaml"), "p.yaml", "");
  double step_x_m = 0, step_y_m = 0, t_ss_s = 0;
  r.Read("t_ss_s", t_ss_s, 0, 1);
  r.Read("step_y_m", step_y_m, -1, 1);
  r.Read("step_x_m", step_x_m, -1, 1);
  EXPECT_EQ(Message([&] { r.RejectUnknownKeys(); }),
            "p.yaml: stp_x_m: expected a known key, got unknown key \"stp_x_m\"; did you mean step_x_m? (the other "
            "keys: step_y_m, t_ss_s)");
}

TEST(StrictYaml, AnUnknownKeyFarFromEveryKnownKeyListsThemAll) {
  YamlReader r(ParseYamlText("colour: red\n", "p.yaml"), "p.yaml", "");
  double step_x_m = 0, t_ss_s = 0;
  r.Read("t_ss_s", t_ss_s, 0, 1);
  r.Read("step_x_m", step_x_m, -1, 1);
  EXPECT_EQ(Message([&] { r.RejectUnknownKeys(); }),
            "p.yaml: colour: expected one of the keys {step_x_m, t_ss_s}, got unknown key \"colour\"");
  EXPECT_EQ(NearestKey("step_xm", {"step_x_m", "step_y_m"}), std::optional<std::string>("step_x_m"));
  EXPECT_EQ(NearestKey("gravity", {"step_x_m", "step_y_m"}), std::nullopt);
}

TEST(StrictYaml, ADirectoryIsNoYamlFile) {
  const std::string dir = ::testing::TempDir();
  EXPECT_EQ(Message([&] { LoadYamlFile(dir); }), dir + ": expected a YAML file, got a directory");
  EXPECT_EQ(Message([&] { LoadYamlFile(dir + "/no_such.yaml"); }),
            dir + "/no_such.yaml: expected a readable YAML file, got no such file");
}

TEST(StrictYaml, QuoteInputCutsAtALineOr80BytesAndHidesControlCharacters) {
  EXPECT_EQ(QuoteInput("fast"), "\"fast\"");
  EXPECT_EQ(QuoteInput(""), "\"\"");
  EXPECT_EQ(QuoteInput("a\tb\x01"), "\"a?b?\"");
  EXPECT_EQ(QuoteInput("one\r\ntwo"), "\"one...\"");
  EXPECT_EQ(QuoteInput(std::string(80, 'x')), "\"" + std::string(80, 'x') + "\"");
  EXPECT_EQ(QuoteInput(std::string(81, 'x')), "\"" + std::string(80, 'x') + "...\"");
  // 79 ASCII bytes, then a 2-byte character across the limit: it is left out whole.
  EXPECT_EQ(QuoteInput(std::string(79, 'x') + "\xc3\xa9tail"), "\"" + std::string(79, 'x') + "...\"");
}

}  // namespace
}  // namespace naowalk::sim
