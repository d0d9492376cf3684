// Summary: the one JSON writer (nlohmann/json) and its text lines; QuoteInput: error messages
// quote at most one line or 80 bytes of what the user gave.
#include "tools/common/summary.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace naowalk::common {
namespace {

// Every value type written and parsed back: strings escaped whatever they hold, NaN and the
// infinities as null (the one rule), nested objects and arrays; the text lines say nan and inf.
TEST(Summary, WritesJsonThatParsesBackWithNonFiniteNumbersAsNull) {
  Summary limit;
  limit.Add("survived_ns", 1.25);
  limit.Add("fell_ns", std::nan(""));
  Summary s;
  s.Add("name", std::string("a \"quoted\"\\ path\nwith\ta\x01 control"));
  s.Add("nan", std::nan(""));
  s.Add("inf", std::numeric_limits<double>::infinity());
  s.Add("count", 42);
  s.Add("big", static_cast<long long>(1) << 62);
  s.Add("flag", true);
  s.AddHash("hash", 0xabcdef0123456789ull);
  s.Add("front", limit);
  s.Add("walks", std::vector<Summary>{limit, limit});
  s.Add("com_m", std::vector<double>{0.5, -1e-3, std::nan("")});
  s.Add("tiny", 5e-324);
  const std::string json = s.ToJson();
  EXPECT_NE(json.find("\"nan\": null"), std::string::npos) << json;
  EXPECT_NE(json.find("\"inf\": null"), std::string::npos) << json;
  EXPECT_EQ(json.find("nan,"), std::string::npos) << json;
  EXPECT_EQ(json.back(), '\n');
  const Summary back = Summary::FromJson(json, "test.json");
  EXPECT_EQ(back.ToJson(), json);
  const std::string text = back.ToText();
  EXPECT_NE(text.find("name: a \"quoted\"\\ path\nwith\ta\x01 control\n"), std::string::npos) << text;
  EXPECT_NE(text.find("count: 42\n"), std::string::npos) << text;
  EXPECT_NE(text.find("hash: abcdef0123456789\n"), std::string::npos) << text;
  EXPECT_NE(text.find("tiny: 5e-324\n"), std::string::npos) << text;
  EXPECT_NE(text.find("front: {\"survived_ns\":1.25,\"fell_ns\":null}\n"), std::string::npos) << text;
  EXPECT_NE(text.find("com_m: [0.5,-0.001,null]\n"), std::string::npos) << text;
  const std::string lines = s.ToText();
  EXPECT_NE(lines.find("nan: nan\ninf: inf\n"), std::string::npos) << lines;
  // Keys keep their order; an array of summaries is a JSON array of their objects.
  EXPECT_LT(json.find("\"name\""), json.find("\"com_m\""));
  const Summary array = Summary::FromJson("{\"a\": " + JsonArray({limit, s}) + "}", "array");
  EXPECT_NE(array.ToJson().find("\"survived_ns\": 1.25"), std::string::npos);
}

TEST(Summary, FromJsonRefusesWhatIsNoObjectNamingTheSource) {
  for (const std::string& bad :
       {std::string("{\"a\": nan}"), std::string("[1, 2]"), std::string("{\"a\": 1"), std::string("")}) {
    try {
      Summary::FromJson(bad, "run/report.json");
      FAIL() << "accepted " << bad;
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()).rfind("run/report.json: expected a JSON object, got ", 0), 0u) << e.what();
    }
  }
}

TEST(QuoteInput, ShortTextIsQuotedWhole) {
  EXPECT_EQ(QuoteInput("fast"), "\"fast\"");
  EXPECT_EQ(QuoteInput(""), "\"\"");
  EXPECT_EQ(QuoteInput(std::string(80, 'x')), "\"" + std::string(80, 'x') + "\"");
}

TEST(QuoteInput, LongOrMultiLineTextIsCut) {
  EXPECT_EQ(QuoteInput(std::string(81, 'x')), "\"" + std::string(80, 'x') + "...\"");
  EXPECT_EQ(QuoteInput("root:x:0:0:root:/root:/bin/bash\ndaemon:x:1:1::/:/bin/sh\n"),
            "\"root:x:0:0:root:/root:/bin/bash...\"");
  EXPECT_EQ(QuoteInput("one\r\ntwo"), "\"one...\"");
}

TEST(QuoteInput, ControlCharactersAndSplitUtf8AreNotPrinted) {
  EXPECT_EQ(QuoteInput("a\tb\x01\x7f"), "\"a?b??\"");
  EXPECT_EQ(QuoteInput(std::string(79, 'x') + "\xc3\xa9tail"), "\"" + std::string(79, 'x') + "...\"");
  EXPECT_EQ(QuoteInput(std::string(78, 'x') + "\xc3\xa9tail"), "\"" + std::string(78, 'x') + "\xc3\xa9...\"");
}

}  // namespace
}  // namespace naowalk::common
