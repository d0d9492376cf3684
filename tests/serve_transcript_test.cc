// The real server's recorded sessions (tests/data/simspark/transcripts/) replayed against
// naowalk serve: the agent's recorded messages go to naowalk serve one by one, and each
// perception that comes back must have the shape of the real server's perception of the same
// index: the same expressions in the same order, the same names (joints, FRPs, GS's fields, the
// kinds of See objects in their order). Values differ (another physics, other beam noise); so
// may whether a foot touches in a given cycle, so FRPs are checked for their place, not their
// presence. What naowalk serve does not write yet is listed below and checked to be missing, so
// that this test fails once it is written and the list must shrink.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <arpa/inet.h>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <thread>

#include "tests/agent_support.h"
#include "tests/serve_client.h"
#include "tools/protocol/frame.h"
#include "tools/server/field_vision.h"
#include "tools/server/server.h"
#include "tools/server/vision_noise.h"

namespace naowalk::server {
namespace {

const std::string kRoot = NAOWALK_SOURCE_DIR;

// A parsed S-expression: an atom, or a list of them.
struct Node {
  std::string atom;
  std::vector<Node> items;
  bool list = false;
  const std::string& head() const {
    static const std::string kNone;
    return list && !items.empty() && !items[0].list ? items[0].atom : kNone;
  }
};

std::vector<Node> ParseAll(const std::string& text) {
  std::vector<Node> stack(1);
  stack[0].list = true;
  std::string atom;
  const auto flush = [&] {
    if (atom.empty()) return;
    Node n;
    n.atom = atom;
    stack.back().items.push_back(n);
    atom.clear();
  };
  for (char c : text) {
    if (c == '(') {
      flush();
      stack.emplace_back();
      stack.back().list = true;
    } else if (c == ')') {
      flush();
      if (stack.size() < 2) break;
      Node done = std::move(stack.back());
      stack.pop_back();
      stack.back().items.push_back(std::move(done));
    } else if (c == ' ') {
      flush();
    } else {
      atom += c;
    }
  }
  return stack[0].items;
}

// The value of (KEY VALUE) inside `node`, or "".
std::string Field(const Node& node, const std::string& key) {
  for (const Node& i : node.items)
    if (i.head() == key && i.items.size() > 1 && !i.items[1].list) return i.items[1].atom;
  return "";
}

// A See object's kind: a landmark (flags and goal posts), B, P, L, mypos, myorien.
std::string SeeKind(const Node& item) {
  const std::string& h = item.head();
  if (!h.empty() && (h[0] == 'F' || h[0] == 'G')) return "landmark";
  return h;
}

// A perception's shape: one entry per expression but the FRPs, and where each FRP sits (the
// entry before it).
struct Shape {
  std::vector<std::string> entries;
  std::map<std::string, std::string> frp_after;
};

Shape ShapeOf(const std::string& message) {
  Shape s;
  for (const Node& e : ParseAll(message)) {
    const std::string& h = e.head();
    if (h == "FRP") {
      s.frp_after[Field(e, "n")] = s.entries.empty() ? "" : s.entries.back();
      continue;
    }
    std::string entry = h;
    if (h == "HJ" || h == "GYR" || h == "ACC") entry += " " + Field(e, "n");
    if (h == "GS")
      for (const Node& i : e.items)
        if (i.list) entry += " " + i.head();
    if (h == "See") {
      std::string last;
      for (size_t k = 1; k < e.items.size(); ++k) {
        const std::string kind = SeeKind(e.items[k]);
        if (kind != last) entry += " " + kind;
        last = kind;
      }
    }
    s.entries.push_back(entry);
  }
  return s;
}

// What naowalk serve does not write yet (docs/agent.md, "Not yet"): type 4's toe FRPs (naowalk's
// world reads a foot and its toe as one sensor). Every kind of See object is written.
const std::set<std::string> kNotYetSeeKinds = {};
const std::set<std::string> kNotYetFrps = {"lf1", "rf1"};

std::string WithoutKinds(std::string entry, const std::set<std::string>& kinds) {
  for (const std::string& k : kinds)
    for (size_t at; (at = entry.find(" " + k)) != std::string::npos &&
                    (at + k.size() + 1 == entry.size() || entry[at + k.size() + 1] == ' ');)
      entry.erase(at, k.size() + 1);
  return entry;
}

using Client = testing::RawClient;

// The robot's own body parts in a See: name -> (distance, horizontal, vertical).
std::map<std::string, std::array<double, 3>> OwnParts(const std::string& message) {
  std::map<std::string, std::array<double, 3>> parts;
  for (const Node& e : ParseAll(message))
    if (e.head() == "See")
      for (const Node& item : e.items)
        if (item.head() == "P")
          for (const Node& part : item.items)
            if (part.list && part.head() != "team" && part.head() != "id" && part.items.size() > 1 &&
                part.items[1].items.size() == 4)
              for (int k = 0; k < 3; ++k)
                parts[part.head()][static_cast<size_t>(k)] =
                    std::stod(part.items[1].items[static_cast<size_t>(k + 1)].atom);
  return parts;
}

// `standing` (S indices): cycles where both robots stand still after the beam, whose own-body
// sightings are compared by value. The stock server adds vision noise (sd 0.15 degrees) and a
// calibration offset fixed per session (up to 5 mm per axis: at the lower arms, 0.19 m away, up
// to 2.6 degrees), naowalk serve neither (docs/agent.md, "Not yet"): so within 0.02 m and
// 3.5 degrees.
// The perceptions naowalk serve sends for a transcript's agent messages, one per message.
std::vector<std::string> Replay(const std::vector<agent::testing::TranscriptLine>& lines,
                                std::vector<std::string>* log = nullptr) {
  ServeOptions o;
  o.port = o.monitor_port = 0;
  o.models_dir = kRoot + "/models";
  o.perception = StockSettings();     // the transcripts' scene: the stock one
  o.perception.vision_noise = false;  // so that the real server's noise alone parts the values
  o.log = [log](const std::string& line) {
    if (log) log->push_back(line);
  };
  Server server(o);
  std::thread thread([&] { server.Run(); });
  std::vector<std::string> served;
  {
    Client client(server.port());
    for (const auto& line : lines) {
      if (line.from != 'A') continue;
      client.Send(line.payload);
      served.push_back(client.Receive());
      if (served.back().empty()) break;
    }
  }
  server.Stop();
  thread.join();
  return served;
}

void ReplayAndCompareShapes(const std::string& transcript, std::pair<size_t, size_t> standing) {
  const auto lines = agent::testing::LoadTranscript(transcript);
  const std::vector<std::string> recorded = agent::testing::ServerMessages(lines);
  const std::vector<std::string> served = Replay(lines);
  ASSERT_EQ(served.size(), recorded.size());

  std::map<std::string, std::string> recorded_frp_after, served_frp_after;
  std::set<std::string> missing_kinds, missing_frps;
  for (size_t k = 0; k < served.size(); ++k) {
    SCOPED_TRACE(transcript + ", S " + std::to_string(k));
    const Shape want = ShapeOf(recorded[k]), got = ShapeOf(served[k]);
    ASSERT_EQ(want.entries.size(), got.entries.size()) << "recorded: " << recorded[k] << "\nserved: " << served[k];
    for (size_t e = 0; e < want.entries.size(); ++e) {
      const std::string expected = WithoutKinds(want.entries[e], kNotYetSeeKinds);
      EXPECT_EQ(expected, got.entries[e]);
      if (expected != want.entries[e]) missing_kinds.insert(want.entries[e]);
    }
    for (const auto& [name, after] : want.frp_after) {
      recorded_frp_after[name] = after;
      if (kNotYetFrps.count(name)) missing_frps.insert(name);
    }
    for (const auto& [name, after] : got.frp_after) served_frp_after[name] = after;
    if (k < standing.first || k > standing.second) continue;
    const auto want_parts = OwnParts(recorded[k]), got_parts = OwnParts(served[k]);
    EXPECT_EQ(want_parts.size(), got_parts.size()) << served[k];
    for (const auto& [name, pol] : want_parts) {
      ASSERT_TRUE(got_parts.count(name)) << name;
      EXPECT_NEAR(got_parts.at(name)[0], pol[0], 0.02) << name;
      EXPECT_NEAR(got_parts.at(name)[1], pol[1], 3.5) << name;
      EXPECT_NEAR(got_parts.at(name)[2], pol[2], 3.5) << name;
    }
  }
  for (const auto& [name, after] : served_frp_after) {
    EXPECT_EQ(kNotYetFrps.count(name), 0u) << name << " is written now: take it off kNotYetFrps";
    EXPECT_EQ(after, recorded_frp_after[name]) << "FRP " << name << " sits after " << after;
  }
  for (const auto& [name, after] : recorded_frp_after)
    if (!kNotYetFrps.count(name)) EXPECT_TRUE(served_frp_after.count(name)) << "FRP " << name << " never written";
  const Shape first_vision = ShapeOf(served[3]);
  std::string example;
  for (const std::string& e : first_vision.entries) example += (example.empty() ? "" : ", ") + e;
  std::printf(
      "serve_transcript: %s: %zu perceptions of the shape of the real server's (S 3: %s); not yet written: "
      "%zu kinds of See entries, toe FRPs %s\n",
      transcript.c_str(), served.size(), example.c_str(), missing_kinds.size(),
      missing_frps.empty() ? "none" : "lf1, rf1");
}

TEST(ServeTranscript, TypeZeroPerceptionsHaveTheRealServersShape) {
  ReplayAndCompareShapes("transcript_type0_stock.txt", {10, 102});
}

TEST(ServeTranscript, TypeFourPerceptionsHaveTheRealServersShape) {
  ReplayAndCompareShapes("transcript_type4_stock.txt", {10, 32});
}

// (say naowalk1) in A 22: the real server's S 24, and only it, carries (hear naowalk 0.00 self
// naowalk1) right after GS; naowalk serve's too. A say the server drops is dropped with a line.
TEST(ServeTranscript, AnAgentHearsItsOwnSayInTheSecondPerceptionAfterIt) {
  ReplayAndCompareShapes("transcript_say.txt", {10, 25});
  auto lines = agent::testing::LoadTranscript("transcript_say.txt");
  const std::vector<std::string> recorded = agent::testing::ServerMessages(lines);
  const std::vector<std::string> served = Replay(lines);
  ASSERT_EQ(served.size(), 26u);
  const std::string hear = "(pm BeforeKickOff))(hear naowalk 0.00 self naowalk1)(GYR";
  for (size_t k = 0; k < served.size(); ++k) {
    EXPECT_EQ(recorded[k].find(hear) != std::string::npos, k == 24) << "recorded S " << k;
    EXPECT_EQ(served[k].find(hear) != std::string::npos, k == 24) << "served S " << k << ": " << served[k];
  }
  // The same session with a say of 21 characters: no hear, one line.
  for (auto& line : lines)
    if (line.payload.rfind("(say naowalk1)", 0) == 0) line.payload.replace(5, 8, "naowalk1naowalk1naowa");
  std::vector<std::string> log;
  const std::vector<std::string> dropped = Replay(lines, &log);
  for (const std::string& m : dropped) EXPECT_EQ(m.find("(hear"), std::string::npos) << m;
  size_t lines_naming_it = 0;
  for (const std::string& l : log) lines_naming_it += l.find("(say naowalk1naowalk1naowa)") != std::string::npos;
  EXPECT_EQ(lines_naming_it, 1u);
}

// The stock camera's noise (tools/server/vision_noise.h), drawn 4000 times for a camera that
// stands still: every object's angles scatter with the server's sigmas, its distance with
// 0.0965% of itself, around where the calibration offset (fixed, within 5 mm per axis) puts it;
// the same seed draws the same noise; without noise the See is the exact one.
TEST(ServeVisionNoise, TheStockCameraScattersAsTheServersAroundItsCalibrationOffset) {
  const Eigen::Isometry3d T_WC = Eigen::Translation3d(-10.0, 0.0, 0.54) * Eigen::Isometry3d::Identity();
  protocol::SeeText exact;
  SeeField(T_WC, &exact);
  ASSERT_GT(exact.object_count, 2);
  VisionNoise noise(VisionNoiseSettings{}, 7);
  for (int k = 0; k < 3; ++k) EXPECT_LE(std::abs(noise.calibration()[k]), 0.005);
  EXPECT_GT(noise.calibration().norm(), 0.0);
  // Where the offset alone puts each object.
  VisionNoiseSettings offset_only;
  offset_only.distance_sigma = offset_only.horizontal_sigma_deg = offset_only.vertical_sigma_deg = 0.0;
  VisionNoise calibrated(offset_only, 7);
  protocol::SeeText shifted;
  SeeField(T_WC, &shifted, &calibrated);
  ASSERT_EQ(shifted.object_count, exact.object_count);
  constexpr int kDraws = 4000;
  const int n = exact.object_count;
  std::vector<std::array<double, 3>> sum(static_cast<size_t>(n)), sum2(static_cast<size_t>(n));
  for (int d = 0; d < kDraws; ++d) {
    protocol::SeeText see;
    SeeField(T_WC, &see, &noise);
    ASSERT_EQ(see.object_count, n);
    for (int i = 0; i < n; ++i) {
      const protocol::Polar& q = see.objects[static_cast<size_t>(i)].pol;
      const protocol::Polar& c = shifted.objects[static_cast<size_t>(i)].pol;
      const double e[3] = {(q.distance_m - c.distance_m) / c.distance_m * 100.0, q.horizontal_deg - c.horizontal_deg,
                           q.vertical_deg - c.vertical_deg};
      for (int k = 0; k < 3; ++k) {
        sum[static_cast<size_t>(i)][static_cast<size_t>(k)] += e[k];
        sum2[static_cast<size_t>(i)][static_cast<size_t>(k)] += e[k] * e[k];
      }
    }
  }
  const double sigma[3] = {0.0965, 0.1480, 0.1225};
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      const double mean = sum[static_cast<size_t>(i)][static_cast<size_t>(k)] / kDraws;
      const double sd = std::sqrt(sum2[static_cast<size_t>(i)][static_cast<size_t>(k)] / kDraws - mean * mean);
      EXPECT_NEAR(mean, 0.0, 4.0 * sigma[k] / std::sqrt(kDraws)) << exact.objects[static_cast<size_t>(i)].name << k;
      EXPECT_NEAR(sd, sigma[k], 0.06 * sigma[k]) << exact.objects[static_cast<size_t>(i)].name << k;  // 4 se of an sd
    }
  // The same seed, the same noise; a second seed another offset.
  VisionNoise again(VisionNoiseSettings{}, 7), other(VisionNoiseSettings{}, 8);
  EXPECT_EQ(again.calibration(), VisionNoise(VisionNoiseSettings{}, 7).calibration());
  EXPECT_NE(again.calibration(), other.calibration());
  VisionNoiseSettings off;
  off.enabled = false;
  VisionNoise none(off, 7);
  protocol::SeeText plain;
  SeeField(T_WC, &plain, &none);
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(plain.objects[static_cast<size_t>(i)].pol.horizontal_deg,
              exact.objects[static_cast<size_t>(i)].pol.horizontal_deg);
    EXPECT_EQ(plain.objects[static_cast<size_t>(i)].pol.distance_m,
              exact.objects[static_cast<size_t>(i)].pol.distance_m);
  }
}

}  // namespace
}  // namespace naowalk::server
