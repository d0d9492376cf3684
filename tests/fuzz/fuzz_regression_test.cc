// Replays every file under tests/fuzz/corpus/<target>/ and tests/fuzz/regressions/<target>/
// through the fuzz target's entry function, each in a forked child so that one crashing input
// neither hides the others nor takes the test binary down. Strict: every input must return 0
// within kTimeoutS; a failing input is reported by path with the child's exit status.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "tests/fuzz/fuzz_targets.h"
#include "tools/optimize/checkpoint.h"

namespace naowalk::fuzz {
namespace {

namespace fs = std::filesystem;

using FuzzFunction = int (*)(const uint8_t*, size_t);

// An input that takes longer than this is a hang (the fuzzers use -timeout=10; sanitizer
// builds are several times slower than libFuzzer's).
constexpr unsigned kTimeoutS = 60;

// Exit codes of the child besides 0.
constexpr int kExitNonZeroReturn = 2;
constexpr int kExitException = 3;

std::vector<fs::path> Inputs(const std::string& target) {
  std::vector<fs::path> files;
  for (const char* kind : {"corpus", "regressions"}) {
    const fs::path dir = fs::path(NAOWALK_SOURCE_DIR) / "tests/fuzz" / kind / target;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(dir, ec))
      if (entry.is_regular_file() && entry.path().filename().string()[0] != '.')  // not .gitkeep
        files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Runs one input in a child; returns "" on success or what went wrong.
std::string RunOne(FuzzFunction function, const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof()) return "unreadable";
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) return std::string("fork failed: ") + std::strerror(errno);
  if (pid == 0) {
    alarm(kTimeoutS);
    int rc = 0;
    try {
      rc = function(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: undocumented exception escaped: %s\n", path.c_str(), e.what());
      std::fflush(stderr);
      _exit(kExitException);
    } catch (...) {
      std::fprintf(stderr, "%s: undocumented non-std exception escaped\n", path.c_str());
      std::fflush(stderr);
      _exit(kExitException);
    }
    _exit(rc == 0 ? 0 : kExitNonZeroReturn);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return "waitpid failed";
  if (WIFEXITED(status)) {
    switch (WEXITSTATUS(status)) {
      case 0: return "";
      case kExitNonZeroReturn: return "target returned non-zero";
      case kExitException: return "an undocumented exception escaped";
      default: return "exit status " + std::to_string(WEXITSTATUS(status)) + " (sanitizer report?)";
    }
  }
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    if (sig == SIGALRM) return "hang: still running after " + std::to_string(kTimeoutS) + " s";
    return std::string("killed by signal ") + std::to_string(sig) + " (" + strsignal(sig) + ")";
  }
  return "unknown child status";
}

void ReplayAll(const std::string& target, FuzzFunction function) {
  const std::vector<fs::path> files = Inputs(target);
  ASSERT_FALSE(files.empty()) << "no seed corpus for " << target;
  int failed = 0;
  for (const fs::path& file : files) {
    const std::string error = RunOne(function, file);
    if (!error.empty()) {
      ++failed;
      ADD_FAILURE() << target << ": " << file.string() << ": " << error;
    }
  }
  std::printf("%s: %zu inputs replayed, %d failed\n", target.c_str(), files.size(), failed);
}

TEST(FuzzRegression, Urdf) { ReplayAll("fuzz_urdf", FuzzUrdf); }
TEST(FuzzRegression, WorldConfig) { ReplayAll("fuzz_world_config", FuzzWorldConfig); }
TEST(FuzzRegression, ScenarioParams) { ReplayAll("fuzz_scenario_params", FuzzScenarioParams); }
TEST(FuzzRegression, Checkpoint) { ReplayAll("fuzz_checkpoint", FuzzCheckpoint); }
TEST(FuzzRegression, GaConfig) { ReplayAll("fuzz_ga_config", FuzzGaConfig); }
TEST(FuzzRegression, GoldenRun) { ReplayAll("fuzz_golden_run", FuzzGoldenRun); }
TEST(FuzzRegression, Perception) { ReplayAll("fuzz_perception", FuzzPerception); }
TEST(FuzzRegression, ServerInput) { ReplayAll("fuzz_server_input", FuzzServerInput); }

// A blind mutation fuzzer for the network's readers, so that the sanitizer job fuzzes them on
// every run without libFuzzer (gcc): kMutations inputs made from the seed corpus by a seeded
// mutator (bit flips, bytes, the protocol's tokens, cuts, repeats, splices), run in one forked
// child. Deterministic: the same inputs every run. The input that fails is kept in a file
// whose path the failure names, ready for tests/fuzz/regressions/.
constexpr int kMutations = 20000;

class Mutator {
 public:
  explicit Mutator(uint64_t seed) : state_(seed) {}
  uint64_t Next() {  // SplitMix64
    uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  size_t Below(size_t n) { return n == 0 ? 0 : static_cast<size_t>(Next() % n); }

  std::string Mutate(const std::vector<std::string>& seeds) {
    static const char* const kTokens[] = {"(",
                                          ")",
                                          " ",
                                          "(syn)",
                                          "(say ",
                                          "(hear ",
                                          "(See ",
                                          "(P ",
                                          "(pol ",
                                          "(team ",
                                          "(HJ (n ",
                                          "(FRP (n ",
                                          "(beam ",
                                          "(init ",
                                          "(scene ",
                                          "(he1 ",
                                          "(lle7 ",
                                          "nan",
                                          "-0",
                                          "1e308",
                                          "-1e-320",
                                          "99999999999",
                                          "rf1",
                                          "(pm ",
                                          "(time ",
                                          "(agent ",
                                          "(ball ",
                                          "(playMode ",
                                          "(killsim)",
                                          "(mypos ",
                                          "(GS (unum ",
                                          "rsg/agent/nao/nao_hetero.rsg 4",
                                          "\xff\xff\xff\x7f"};
    std::string s = seeds[Below(seeds.size())];
    const int operations = 1 + static_cast<int>(Below(4));
    for (int k = 0; k < operations; ++k) {
      const size_t at = Below(s.size() + 1);
      switch (Below(7)) {
        case 0:
          if (!s.empty()) s[Below(s.size())] ^= static_cast<char>(1u << Below(8));
          break;
        case 1: s.insert(at, 1, static_cast<char>(Below(256))); break;
        case 2: s.insert(at, kTokens[Below(std::size(kTokens))]); break;
        case 3: s.erase(at, Below(s.size() - std::min(at, s.size()) + 1)); break;
        case 4: {
          const size_t n = Below(std::min<size_t>(64, s.size() - std::min(at, s.size())) + 1);
          s.insert(at, s.substr(at, n));
          break;
        }
        case 5: {
          const std::string& other = seeds[Below(seeds.size())];
          const size_t from = Below(other.size() + 1);
          s = s.substr(0, at) + other.substr(from);
          break;
        }
        default:
          if (!s.empty()) s[Below(s.size())] = "()0123456789 .-e"[Below(16)];
      }
    }
    return s;
  }

 private:
  uint64_t state_;
};

void FuzzMutations(const std::string& target, FuzzFunction function, uint64_t seed) {
  std::vector<std::string> seeds;
  for (const fs::path& file : Inputs(target)) {
    std::ifstream in(file, std::ios::binary);
    seeds.emplace_back((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  ASSERT_FALSE(seeds.empty()) << "no seed corpus for " << target;
  const fs::path last = fs::temp_directory_path() / ("naowalk_" + target + "_" + std::to_string(getpid()) + ".last");
  std::fflush(nullptr);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    alarm(kTimeoutS * 5);
    Mutator mutator(seed);
    for (int k = 0; k < kMutations; ++k) {
      const std::string input = mutator.Mutate(seeds);
      std::ofstream(last, std::ios::binary | std::ios::trunc) << input;
      try {
        if (function(reinterpret_cast<const uint8_t*>(input.data()), input.size()) != 0) _exit(kExitNonZeroReturn);
      } catch (...) {
        _exit(kExitException);
      }
    }
    _exit(0);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  EXPECT_TRUE(ok) << target << ": a mutated input failed (exit " << (WIFEXITED(status) ? WEXITSTATUS(status) : -1)
                  << ", signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0) << "); the input is in " << last;
  if (ok) fs::remove(last);
  std::printf("%s: %d mutated inputs, %s\n", target.c_str(), kMutations, ok ? "none failed" : "one failed");
}

TEST(FuzzMutation, ServerInput) { FuzzMutations("fuzz_server_input", FuzzServerInput, 31); }
TEST(FuzzMutation, Perception) { FuzzMutations("fuzz_perception", FuzzPerception, 32); }

// The seed checkpoints must be accepted, so the payload fuzzing starts from valid states:
// the checksum the target recomputes agrees with the optimiser's own.
TEST(FuzzRegression, SeedCheckpointsAreValid) {
  for (const fs::path& file : Inputs("fuzz_checkpoint")) {
    if (file.parent_path().filename() != "fuzz_checkpoint" || file.parent_path().parent_path().filename() != "corpus")
      continue;
    std::ifstream in(file, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (bytes.rfind("NWOPTCK1", 0) != 0 && bytes.rfind("NWOPTCK2", 0) != 0 && bytes.rfind("NWOPTCK3", 0) != 0)
      continue;  // deliberately corrupt seeds
    EXPECT_NO_THROW(optimize::DecodeCheckpoint(bytes, file.string())) << file;
  }
}

}  // namespace
}  // namespace naowalk::fuzz
