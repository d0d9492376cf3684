// Subcommands still being built.
#include <stdexcept>

#include "tools/commands.h"

namespace naowalk::cli {
int RunLqg(const Words&) { throw std::runtime_error("lqg: not built yet"); }
int RunOptimize(const Words&, int, char**) { throw std::runtime_error("optimize: not built yet"); }
int RunRender(const Words&) { throw std::runtime_error("render: not built yet"); }
}  // namespace naowalk::cli
