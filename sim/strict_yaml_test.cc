// Strict YAML messages quote at most one line or 80 bytes of the input, so a wrong file given
// as a config (naowalk walk --params /etc/passwd) does not end up in the message whole.
#include "sim/strict_yaml.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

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
  EXPECT_EQ(Message([&] { YamlReader(ParseYamlText(passwd, "passwd")); }),
            "passwd: top level: expected a mapping of keys, got \"" + folded.substr(0, 80) + "...\"");
}

TEST(StrictYaml, AMultiLineValueIsQuotedByItsFirstLine) {
  YamlReader r(ParseYamlText("step_s: |\n  first line\n  second line\n", "f.yaml"));
  double step_s = 0.02;
  EXPECT_EQ(Message([&] { r.Read("step_s", step_s, 0.0, 1.0, "s"); }),
            "f.yaml: step_s: expected a number in [0, 1] s, got \"first line...\"");
}

TEST(StrictYaml, AnUnknownLongKeyIsQuotedAsAnExcerpt) {
  const std::string key(200, 'k');
  YamlReader r(ParseYamlText(key + ": 1\n", "f.yaml"));
  const std::string message = Message([&] { r.RejectUnknownKeys(); });
  EXPECT_NE(message.find("got unknown key \"" + std::string(80, 'k') + "...\""), std::string::npos) << message;
}

TEST(StrictYaml, AnUnknownKeyNamesTheNearestKnownKeyFirst) {
  YamlReader r(ParseYamlText("stp_x_m: 0.05\n", "p.yaml"));
  double step_x_m = 0, step_y_m = 0, t_ss_s = 0;
  r.Read("t_ss_s", t_ss_s, 0, 1);
  r.Read("step_y_m", step_y_m, -1, 1);
  r.Read("step_x_m", step_x_m, -1, 1);
  EXPECT_EQ(Message([&] { r.RejectUnknownKeys(); }),
            "p.yaml: stp_x_m: expected a known key, got unknown key \"stp_x_m\"; did you mean step_x_m? (the other "
            "keys: step_y_m, t_ss_s)");
}

TEST(StrictYaml, AnUnknownKeyFarFromEveryKnownKeyListsThemAll) {
  YamlReader r(ParseYamlText("colour: red\n", "p.yaml"));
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

// A sequence of mappings: each entry is read with its own path and its unknown keys rejected; a
// missing or null key is empty; anything else is named in the message.
TEST(StrictYaml, ReadSequenceReadsEachEntryAsAMapping) {
  const YamlDocument doc = ParseYamlText("pushes:\n  - {at_s: 1}\n  - {at_s: 2}\nnone:\n", "s.yaml");
  YamlReader r(doc);
  std::vector<double> at;
  std::vector<size_t> indices;
  const size_t count = r.ReadSequence("pushes", "a sequence of pushes", [&](YamlReader& p, size_t i) {
    double t = 0;
    p.Read("at_s", t, 0, 10, "s");
    at.push_back(t);
    indices.push_back(i);
    EXPECT_EQ(p.Where("at_s"), "s.yaml: pushes[" + std::to_string(i) + "].at_s");
  });
  EXPECT_EQ(count, 2u);
  EXPECT_EQ(at, (std::vector<double>{1, 2}));
  EXPECT_EQ(indices, (std::vector<size_t>{0, 1}));
  EXPECT_EQ(r.ReadSequence("none", "a sequence", [](YamlReader&, size_t) { ADD_FAILURE(); }), 0u);
  EXPECT_EQ(r.ReadSequence("missing", "a sequence", [](YamlReader&, size_t) { ADD_FAILURE(); }), 0u);
  EXPECT_NO_THROW(r.RejectUnknownKeys());  // every key was asked for

  auto read = [](const std::string& yaml) {
    return Message([&] {
      YamlReader reader(ParseYamlText(yaml, "s.yaml"));
      reader.ReadSequence("pushes", "a sequence of {at_s}", [](YamlReader& p, size_t) {
        double t = 0;
        p.Read("at_s", t, 0, 10, "s");
      });
    });
  };
  EXPECT_EQ(read("pushes: 5\n"), "s.yaml: pushes: expected a sequence of {at_s}, got \"5\"");
  EXPECT_EQ(read("pushes: {at_s: 1}\n"), "s.yaml: pushes: expected a sequence of {at_s}, got a mapping");
  EXPECT_EQ(read("pushes: [7]\n"), "s.yaml: pushes[0]: expected a mapping of keys, got \"7\"");
  EXPECT_EQ(read("pushes: [{at_s: 1}, {at_s: 11}]\n"),
            "s.yaml: pushes[1].at_s: expected a number in [0, 10] s, got \"11\"");
  EXPECT_EQ(read("pushes: [{at_s: 1, force: 2}]\n"),
            "s.yaml: pushes[0].force: expected one of the keys {at_s}, got unknown key \"force\"");
}

TEST(StrictYaml, ReadNumberOrTakesANumberInRangeOrTheWord) {
  YamlReader r(ParseYamlText("a: 0.1\nb: params\nc: 0.5\nd: [1]\n", "s.yaml"));
  double a = 0, b = 7, c = 0, d = 0, e = 3;
  EXPECT_FALSE(r.ReadNumberOr("a", "params", a, -0.2, 0.2, "m"));
  EXPECT_EQ(a, 0.1);
  EXPECT_TRUE(r.ReadNumberOr("b", "params", b, -0.2, 0.2, "m"));
  EXPECT_EQ(b, 7);  // unchanged
  EXPECT_EQ(Message([&] { r.ReadNumberOr("c", "params", c, -0.2, 0.2, "m"); }),
            "s.yaml: c: expected a number in [-0.2, 0.2] m or params, got \"0.5\"");
  EXPECT_EQ(Message([&] { r.ReadNumberOr("d", "params", d, -1, 1); }),
            "s.yaml: d: expected a number in [-1, 1] or params, got a sequence");
  EXPECT_FALSE(r.ReadNumberOr("e", "params", e, -1, 1));
  EXPECT_EQ(e, 3);  // missing: unchanged
}

TEST(StrictYaml, ReadWithACallersRuleSaysWhatTheRuleExpects) {
  YamlReader r(ParseYamlText("x: 0.5\nn: 12\nbig: 1e3\n", "s.yaml"));
  double x = 0;
  int64_t n = 0, big = 0;
  const auto zero_or_one_to_two = [](double v) { return v == 0 || (v >= 1 && v <= 2); };
  EXPECT_EQ(Message([&] { r.Read("x", x, "0 or a number in [1, 2]", zero_or_one_to_two); }),
            "s.yaml: x: expected 0 or a number in [1, 2], got \"0.5\"");
  r.Read("n", n, "an even integer", [](int64_t v) { return v % 2 == 0; });
  EXPECT_EQ(n, 12);
  // A 64-bit integer is digits only, as Read(int64_t&, min, max) reads it.
  EXPECT_EQ(Message([&] { r.Read("big", big, "an integer", [](int64_t) { return true; }); }),
            "s.yaml: big: expected an integer, got \"1e3\"");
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
