// The S-expression reader moved to the protocol library (tools/protocol/sexp.h); the agent's
// code keeps its names.
#pragma once

#include "tools/protocol/sexp.h"

namespace naowalk::agent {

using protocol::Excerpt;
using protocol::ListName;
using protocol::SexpNode;
using protocol::SexpParser;

}  // namespace naowalk::agent
