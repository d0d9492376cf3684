// The error of every naowalk configuration reader (sim/strict_yaml.h and its users).
#pragma once

#include <stdexcept>

namespace naowalk::sim {

// Thrown for a bad configuration file or value: names the file, the key, expected and got.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace naowalk::sim
