// Subcommands still being built.
#include <stdexcept>

#include "tools/commands.h"

namespace naowalk::cli {
int RunRender(const Words&) { throw std::runtime_error("render: not built yet"); }
}  // namespace naowalk::cli
