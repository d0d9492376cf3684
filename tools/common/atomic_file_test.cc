// Atomic output files: a failed write (file-size limit standing in for a full disk, a missing
// directory) throws naming the path and leaves the old file and no temporary behind; stale
// temporaries of killed processes are removed, those of live ones kept.
#include "tools/common/atomic_file.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace naowalk::common {
namespace {

namespace fs = std::filesystem;

class AtomicFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("naowalk_atomic_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  int FileCount() const {
    int n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_)) ++n;
    return n;
  }
  fs::path dir_;
};

TEST_F(AtomicFile, WriteReplacesTheFileWhole) {
  const std::string path = (dir_ / "out.txt").string();
  WriteFileAtomically(path, "first");
  WriteFileAtomically(path, "second, longer");
  EXPECT_EQ(ReadFile(path), "second, longer");
  EXPECT_EQ(FileCount(), 1);
}

// RLIMIT_FSIZE makes write() fail (EFBIG) like a full disk (ENOSPC) does, in a child process so
// the limit and SIGXFSZ stay there. tools/disk_full_test.sh covers a real full filesystem.
TEST_F(AtomicFile, FailedWriteKeepsTheOldFileAndNamesThePath) {
  const std::string path = (dir_ / "results.csv").string();
  WriteFileAtomically(path, "old results\n");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{4096, 4096};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    try {
      WriteFileAtomically(path, std::string(100000, 'x'));
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      const bool names_path = what.find(path) != std::string::npos && what.find("write error") != std::string::npos;
      ::_exit(names_path ? 0 : 2);
    }
    ::_exit(1);  // no error: the limit was not hit
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "1: the write did not fail; 2: the message lacks the path";
  EXPECT_EQ(ReadFile(path), "old results\n");
  EXPECT_EQ(FileCount(), 1) << "a temporary file was left behind";
}

TEST_F(AtomicFile, MissingDirectoryIsAnErrorNamingThePath) {
  const std::string path = (dir_ / "no_such_dir" / "x.yaml").string();
  try {
    WriteFileAtomically(path, "x");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_THROW(CheckDirectoryWritable((dir_ / "no_such_dir").string()), std::runtime_error);
  EXPECT_NO_THROW(CheckDirectoryWritable(dir_.string()));
  EXPECT_THROW(ReadFile((dir_ / "none").string()), std::runtime_error);
}

TEST_F(AtomicFile, StaleTemporariesOfDeadProcessesAreRemoved) {
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) ::_exit(0);
  ASSERT_EQ(::waitpid(child, nullptr, 0), child);  // its pid is now free: a dead writer
  const std::string dead = std::to_string(child), alive = std::to_string(::getppid());
  const std::vector<std::string> names = {"checkpoint.bin.tmp." + dead, "history.csv.tmp." + dead,
                                          "history.csv.tmp." + alive, "notes.tmp.txt", "checkpoint.bin"};
  for (const std::string& name : names) WriteFileAtomically((dir_ / name).string(), "x");
  EXPECT_EQ(RemoveStaleTemporaries(dir_.string()), 2);
  EXPECT_TRUE(fs::exists(dir_ / ("history.csv.tmp." + alive)));
  EXPECT_TRUE(fs::exists(dir_ / "notes.tmp.txt"));
  EXPECT_TRUE(fs::exists(dir_ / "checkpoint.bin"));
  EXPECT_EQ(FileCount(), 3);
  EXPECT_EQ(RemoveStaleTemporaries((dir_ / "missing").string()), 0);
}

}  // namespace
}  // namespace naowalk::common
