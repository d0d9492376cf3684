// The data directory is found next to the executable, installed or in the build tree, and a
// missing one is a clear error naming where it looked.
#include "tools/common/data_dir.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <string>

namespace naowalk::common {
namespace {

namespace fs = std::filesystem;

TEST(DataDir, FindsShareNaowalkBesideTheBinDirectory) {
  const fs::path prefix = fs::temp_directory_path() / ("naowalk_data_dir_test_" + std::to_string(getpid()));
  fs::create_directories(prefix / "bin");
  fs::create_directories(prefix / "share" / "naowalk" / "configs");
  EXPECT_EQ(DataDirForExecutable((prefix / "bin" / "naowalk").string()),
            fs::canonical(prefix / "share" / "naowalk").string());
  fs::remove_all(prefix);
}

TEST(DataDir, MissingDataNamesThePathTried) {
  try {
    DataDirForExecutable("/nonexistent_naowalk_prefix/bin/naowalk");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_naowalk_prefix/share/naowalk"), std::string::npos) << e.what();
  }
}

TEST(DataDir, BuildTreeBinaryFindsTheSourceData) {
  const std::string dir = DataDirForExecutable(std::string(NAOWALK_BINARY_DIR) + "/tools/naowalk");
  EXPECT_TRUE(fs::exists(fs::path(dir) / "models" / "nao_type0.urdf"));
  EXPECT_TRUE(fs::exists(fs::path(dir) / "configs" / "walk_forward.yaml"));
}

}  // namespace
}  // namespace naowalk::common
