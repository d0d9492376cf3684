// One rule for reading an input file whole, header-only so that every layer (sim, the tools'
// common code, the loop, the optimiser) shares it without linking another. A directory opens
// as an empty stream on Linux; here it is an error, never an empty file.
#pragma once

#include <cerrno>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>

#include <filesystem>

namespace naowalk {

// Why `path` cannot be read as a file, in the words after "got": "no such file", "a
// directory", "Permission denied", ...; nullopt when it can be opened.
inline std::optional<std::string> UnreadableFileReason(const std::string& path) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (status.type() == std::filesystem::file_type::not_found) return std::string("no such file");
  if (status.type() == std::filesystem::file_type::directory) return std::string("a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::string(errno != 0 ? std::strerror(errno) : "a file that cannot be opened");
  return std::nullopt;
}

// The whole of `path`, or nullopt with `reason` set as UnreadableFileReason gives it (or "a
// read error").
inline std::optional<std::string> ReadInputFile(const std::string& path, std::string& reason) {
  if (auto why = UnreadableFileReason(path)) {
    reason = *why;
    return std::nullopt;
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) {
    reason = "a read error";
    return std::nullopt;
  }
  return text.str();
}

}  // namespace naowalk
