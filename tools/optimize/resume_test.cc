// Kills optimize_test_driver with SIGKILL mid-run, resumes it, and checks the final history
// and best are byte-identical to an uninterrupted run.

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

namespace fs = std::filesystem;

// 16 candidates x 2 repetitions x 4 ms on 2 threads: ~64 ms per generation, 12 generations.
const std::vector<std::string> kProblemArgs = {"--generations", "12", "--sleep-ms", "4"};

std::string ScratchDir(const std::string& name) {
  const fs::path dir = fs::path(NAOWALK_BINARY_DIR) / "optimize_test_tmp" / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir.string();
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

// Starts the driver with stdout/stderr in <out_dir>.log; returns its pid.
pid_t Spawn(const std::string& out_dir, const std::vector<std::string>& extra) {
  std::vector<std::string> args = {OPTIMIZE_TEST_DRIVER, out_dir};
  args.insert(args.end(), kProblemArgs.begin(), kProblemArgs.end());
  args.insert(args.end(), extra.begin(), extra.end());
  const std::string log = out_dir + ".log";
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    FILE* f = std::fopen(log.c_str(), "a");
    if (f) {
      ::dup2(fileno(f), 1);
      ::dup2(fileno(f), 2);
    }
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

int Wait(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

// Runs the driver to completion; returns its exit code.
int RunToEnd(const std::string& out_dir, const std::vector<std::string>& extra) {
  const int status = Wait(Spawn(out_dir, extra));
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

int HistoryRows(const std::string& out_dir) {
  const std::string h = Slurp(out_dir + "/history.csv");
  const int lines = static_cast<int>(std::count(h.begin(), h.end(), '\n'));
  return std::max(0, lines - 1);
}

TEST(OptimizerResume, SigkilledAndResumedRunMatchesUninterruptedRunByteForByte) {
  const std::string base = ScratchDir("resume");
  fs::create_directories(base);
  const std::string reference = base + "/reference";
  ASSERT_EQ(RunToEnd(reference, {"--threads", "2"}), 0) << Slurp(reference + ".log");
  const std::string expected = Slurp(reference + "/history.csv");
  ASSERT_EQ(HistoryRows(reference), 12);

  for (int kill_after : {1, 5, 10}) {
    const std::string dir = base + "/killed_after_" + std::to_string(kill_after);
    const pid_t pid = Spawn(dir, {"--threads", "2"});
    // Poll until checkpoint `kill_after` is on disk (its history line follows it), then
    // SIGKILL: the driver is then inside generation kill_after's evaluations.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (HistoryRows(dir) < kill_after && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    ::kill(pid, SIGKILL);
    const int status = Wait(pid);
    ASSERT_TRUE(WIFSIGNALED(status)) << "driver finished before the kill at " << kill_after;
    const int rows_at_kill = HistoryRows(dir);
    EXPECT_GE(rows_at_kill, kill_after);
    EXPECT_LT(rows_at_kill, 12) << "killed too late to test a resume";

    // Resume with another thread count: threads must not matter.
    ASSERT_EQ(RunToEnd(dir, {"--resume", "--threads", "1"}), 0) << Slurp(dir + ".log");
    EXPECT_EQ(Slurp(dir + "/history.csv"), expected) << "kill after " << kill_after;
    const std::string log = Slurp(dir + ".log");
    const std::string ref_log = Slurp(reference + ".log");
    EXPECT_NE(ref_log.find("best "), std::string::npos);
    // The final line printed ("best <f> after 12 generations, N evaluations") must agree.
    EXPECT_EQ(log.substr(log.rfind("best ")), ref_log.substr(ref_log.rfind("best "))) << log;
  }
}

// The same for UH-CMA-ES, whose noise measure and adapted evaluation count live in the
// checkpoint too: killed inside generation 5, resumed, byte-identical.
TEST(OptimizerResume, SigkilledUhCmaEsRunResumesByteForByte) {
  const std::string base = ScratchDir("resume_uh");
  fs::create_directories(base);
  const std::vector<std::string> uh = {"--algorithm", "cma_es", "--noise-handling", "--noise", "5"};
  auto with = [&](std::vector<std::string> extra) {
    extra.insert(extra.end(), uh.begin(), uh.end());
    return extra;
  };
  const std::string reference = base + "/reference";
  ASSERT_EQ(RunToEnd(reference, with({"--threads", "2"})), 0) << Slurp(reference + ".log");
  const std::string dir = base + "/killed";
  const pid_t pid = Spawn(dir, with({"--threads", "2"}));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (HistoryRows(dir) < 5 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ::kill(pid, SIGKILL);
  ASSERT_TRUE(WIFSIGNALED(Wait(pid))) << "driver finished before the kill";
  EXPECT_LT(HistoryRows(dir), 12);
  ASSERT_EQ(RunToEnd(dir, with({"--resume", "--threads", "1"})), 0) << Slurp(dir + ".log");
  EXPECT_EQ(Slurp(dir + "/history.csv"), Slurp(reference + "/history.csv"));
}

TEST(OptimizerResume, RunWithoutResumeRefusesAnExistingRunDirectory) {
  const std::string base = ScratchDir("refuse");
  fs::create_directories(base);
  const std::string dir = base + "/run";
  ASSERT_EQ(RunToEnd(dir, {"--generations", "2", "--sleep-ms", "0"}), 0);
  const std::string history = Slurp(dir + "/history.csv");
  const std::string checkpoint = Slurp(dir + "/checkpoint.bin");
  EXPECT_EQ(RunToEnd(dir, {"--generations", "2", "--sleep-ms", "0"}), 1);
  EXPECT_NE(Slurp(dir + ".log").find("already holds results"), std::string::npos);
  EXPECT_EQ(Slurp(dir + "/history.csv"), history);
  EXPECT_EQ(Slurp(dir + "/checkpoint.bin"), checkpoint);
}

}  // namespace
