#include "tools/common/data_dir.h"

#include <filesystem>
#include <stdexcept>

namespace naowalk::common {

std::string DataDirForExecutable(const std::string& exe_path) {
  namespace fs = std::filesystem;
  const fs::path data = fs::path(exe_path).parent_path().parent_path() / "share" / "naowalk";
  std::error_code error;
  if (!fs::is_directory(data / "configs", error))
    throw std::runtime_error("naowalk data: expected models/ and configs/ in " + data.string() +
                             " (next to the executable " + exe_path +
                             "), got no configs/ there; run cmake --install or the build tree's binary");
  return fs::weakly_canonical(data, error).string();
}

const std::string& DataDir() {
  static const std::string dir = [] {
    std::error_code error;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
    if (error) throw std::runtime_error("naowalk data: cannot read /proc/self/exe: " + error.message());
    return DataDirForExecutable(exe.string());
  }();
  return dir;
}

}  // namespace naowalk::common
