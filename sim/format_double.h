// The one way naowalk writes a double as text: the shortest decimal that reads back to the
// same bits (std::to_chars), "nan", "inf" and "-inf" for the rest. Summaries, logs, configs
// written back and error messages all use it, so a value prints the same everywhere.
#pragma once

#include <charconv>
#include <cmath>
#include <string>

namespace naowalk {

inline std::string FormatDouble(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[32];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof(buf), value);
  return std::string(buf, r.ptr);
}

}  // namespace naowalk
