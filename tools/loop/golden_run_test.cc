// The golden-run file reader: the committed golden files read and write back byte for byte,
// each kind of malformed file is rejected naming its line, and the comparison names the first
// differing tick and quantity.
#include "tools/loop/golden_run.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace naowalk::loop {
namespace {

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

const std::string kValid =
    "# naowalk golden run\n# fell: false\n# steps: 3\n# sim_time_s: 0.04\n# trajectory_hash: 00000000000000ff\n"
    "t,torso_x,torso_y,torso_z,torso_qw,torso_qx,torso_qy,torso_qz,com_x,com_y,com_z\n"
    "0.02,1,2,3,1,0,0,0,4,5,6\n0.04,1.5,2,3,1,0,0,0,4,5,6\n";

// The message ParseGoldenRun throws for `text`, or "" if it parses.
std::string ErrorOf(const std::string& text) {
  try {
    ParseGoldenRun(text, "g.csv");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

TEST(GoldenRun, CommittedGoldenFilesRoundTripByteForByte) {
  for (const char* name : {"forward", "omni", "lateral", "backward", "turn", "stop-and-go", "stand", "push"}) {
    const std::string path = std::string(NAOWALK_SOURCE_DIR) + "/tests/golden/" + name + ".csv";
    const std::string text = ReadText(path);
    ASSERT_FALSE(text.empty()) << path;
    const GoldenRun run = ParseGoldenRun(text, path);
    EXPECT_GE(run.rows.size(), 500u) << path;
    EXPECT_EQ(GoldenRunToText(run), text) << path;
    EXPECT_FALSE(FirstGoldenDifference(run, run, 0.0).has_value());
  }
}

TEST(GoldenRun, ReadsTheSummaryAndRows) {
  const GoldenRun run = ParseGoldenRun(kValid, "g.csv");
  EXPECT_FALSE(run.fell);
  EXPECT_EQ(run.steps, 3);
  EXPECT_EQ(run.sim_time_s, 0.04);
  EXPECT_EQ(run.trajectory_hash, 0xffu);
  ASSERT_EQ(run.rows.size(), 2u);
  EXPECT_EQ(run.rows[1][1], 1.5);
  EXPECT_EQ(run.rows[1][10], 6.0);
  // CRLF line ends read the same.
  std::string crlf;
  for (char c : kValid) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  EXPECT_EQ(GoldenRunToText(ParseGoldenRun(crlf, "g.csv")), kValid);
}

TEST(GoldenRun, MalformedFilesNameTheLineAndWhatWasExpected) {
  struct Case {
    std::string text, message;
  };
  const std::vector<Case> cases = {
      {"", "g.csv: expected a golden run, got an empty file"},
      {Replace(kValid, "# naowalk golden run", "t,x"), "g.csv:1: expected \"# naowalk golden run\""},
      {Replace(kValid, "# fell: false", "# fell: maybe"), "g.csv:2: expected fell: true or false, got \"maybe\""},
      {Replace(kValid, "# steps: 3", "# steps: -3"), "g.csv:3: expected steps: a non-negative integer"},
      {Replace(kValid, "# sim_time_s: 0.04", "# sim_time_s: nan"), "g.csv:4: expected sim_time_s"},
      {Replace(kValid, "00000000000000ff", "xyz"), "g.csv:5: expected trajectory_hash: 1 to 16 hex digits"},
      {Replace(kValid, "# fell: false\n", "# fell: false\n# fell: true\n"), "g.csv:3: expected one \"# fell:\" line"},
      {Replace(kValid, "# steps: 3\n", "# speed: 3\n"), "g.csv:3: expected a summary line"},
      {Replace(kValid, "# steps: 3\n", ""), "expected a \"# steps:\" line before the columns"},
      {Replace(kValid, "torso_qz,", "torso_qq,"), "g.csv:6: expected the column header"},
      {Replace(kValid, "0.02,1,2,3,1,0,0,0,4,5,6", "0.02,1,2"), "g.csv:7: expected 11 comma-separated numbers, got 3"},
      {Replace(kValid, "0.02,1,2,3,1,0,0,0,4,5,6", "0.02,1,2,3,1,0,0,0,4,5,6,7"),
       "g.csv:7: expected 11 comma-separated numbers, got more"},
      {Replace(kValid, "0.04,1.5", "0.04,inf"), "g.csv:8: expected torso_x: a finite number, got \"inf\""},
      {Replace(kValid, "0.04,1.5", "0.04,1.5x"), "g.csv:8: expected torso_x: a finite number, got \"1.5x\""},
      {Replace(kValid, "0.04,1.5", "0.01,1.5"), "g.csv:8: expected t greater than the previous row's 0.02, got 0.01"},
      {kValid + "\n", "g.csv:9: expected 11 comma-separated numbers, got 1"},
      {"# naowalk golden run\n# fell: false\n", "expected the summary lines and the column header"},
  };
  for (const Case& c : cases) {
    const std::string error = ErrorOf(c.text);
    EXPECT_NE(error.find(c.message), std::string::npos) << "got: " << error << "\nwanted: " << c.message;
  }
}

TEST(GoldenRun, FirstDifferenceNamesTickAndQuantity) {
  const GoldenRun golden = ParseGoldenRun(kValid, "g.csv");
  GoldenRun run = golden;
  run.rows[1][3] += 1e-12;
  EXPECT_EQ(FirstGoldenDifference(golden, run, 0.0).value_or(""),
            "tick 1 (t = 0.04 s): torso_z: golden 3, got 3.000000000001");
  EXPECT_FALSE(FirstGoldenDifference(golden, run, 1e-9).has_value());
  // -0 and +0 differ bit for bit.
  run = golden;
  run.rows[0][5] = -0.0;
  EXPECT_TRUE(FirstGoldenDifference(golden, run, 0.0).has_value());
  run = golden;
  run.rows.pop_back();
  EXPECT_EQ(FirstGoldenDifference(golden, run, 1e-3).value_or(""), "expected 2 ticks, got 1");
  run = golden;
  run.fell = true;
  EXPECT_EQ(FirstGoldenDifference(golden, run, 1e-3).value_or(""), "fell: golden false, got true");
  run = golden;
  run.trajectory_hash = 1;
  EXPECT_EQ(FirstGoldenDifference(golden, run, 0.0).value_or(""),
            "trajectory_hash: golden 00000000000000ff, got 0000000000000001");
  EXPECT_FALSE(FirstGoldenDifference(golden, run, 1e-3).has_value());
}

}  // namespace
}  // namespace naowalk::loop
