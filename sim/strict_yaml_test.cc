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
