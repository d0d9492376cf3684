// Where naowalk's data (models/, configs/) lives, found relative to the running executable:
// <exe dir>/../share/naowalk. An installed binary (<prefix>/bin/naowalk) finds
// <prefix>/share/naowalk; a build-tree binary (build/tools/naowalk) finds build/share/naowalk,
// whose models and configs link to the source tree. No path is compiled in, so an installed
// prefix may be moved.
#pragma once

#include <string>

namespace naowalk::common {

// The data directory for the executable at `exe_path`: <dir of exe_path>/../share/naowalk.
// Throws std::runtime_error naming the path tried when it holds no configs/ folder.
std::string DataDirForExecutable(const std::string& exe_path);

// DataDirForExecutable of this process's executable (/proc/self/exe), resolved once.
const std::string& DataDir();

}  // namespace naowalk::common
