// QuoteInput: error messages quote at most one line or 80 bytes of what the user gave.
#include "tools/common/summary.h"

#include <gtest/gtest.h>

#include <string>

namespace naowalk::common {
namespace {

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
