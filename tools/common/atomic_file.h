// Output files are never left half-written: content goes to "<path>.tmp.<pid>", is flushed to
// disk, then renamed over <path>.
#pragma once

#include <string>

namespace naowalk::common {

// Throws std::runtime_error naming the path on any failure (missing or unwritable directory,
// full disk); the old file, if any, is then untouched.
void WriteFileAtomically(const std::string& path, const std::string& content);

// Throws std::runtime_error naming the directory if files cannot be created in it.
void CheckDirectoryWritable(const std::string& directory);

// The whole file as bytes. Throws std::runtime_error naming the path if it cannot be read.
std::string ReadFile(const std::string& path);

// Deletes the "<name>.tmp.<pid>" files that processes no longer running (killed mid-write)
// left in `directory`; returns how many. Files of a live process are kept.
int RemoveStaleTemporaries(const std::string& directory);

// Directory part of a path ("." if none).
std::string DirectoryOf(const std::string& path);

}  // namespace naowalk::common
