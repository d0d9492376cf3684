#pragma once

// Crash-safe file output for optimiser results.

#include <string>

namespace naowalk::optimize {

// Replaces `path` with `contents` atomically: writes "<path>.tmp", fsyncs it, renames it
// over `path` and fsyncs the directory, so after a crash `path` holds either the old or the
// new contents, never a mix. Throws std::runtime_error "<path>: cannot <step>: <errno text>"
// on failure; `path` is then untouched and the temporary file removed.
void WriteFileAtomically(const std::string& path, const std::string& contents);

// Whole file as bytes. Throws std::runtime_error "<path>: cannot read: <errno text>".
std::string ReadFile(const std::string& path);

}  // namespace naowalk::optimize
