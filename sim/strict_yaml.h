// Strict reading of YAML mappings for every naowalk configuration file: unknown keys are
// errors, values must have the expected type and range, and every message names the file and
// the key path. Include only from .cc files.
#pragma once

#include <yaml-cpp/yaml.h>

#include <functional>
#include <set>
#include <string>
#include <vector>

#include "sim/quote_input.h"

namespace naowalk::sim {

class YamlReader {
 public:
  // `node` must be a mapping (or null, meaning "all defaults").
  YamlReader(const YAML::Node& node, std::string file, std::string path);

  // Each reader marks its key as known; a missing key leaves `value` unchanged.
  void Read(const std::string& key, double& value, double min, double max, const char* unit = "");
  void Read(const std::string& key, int& value, int min, int max);
  void Read(const std::string& key, bool& value);
  void Read(const std::string& key, std::string& value, const std::vector<std::string>& allowed = {});
  void Read(const std::string& key, std::vector<std::string>& value);
  void Read(const std::string& key, std::vector<double>& value, size_t size, double min, double max);
  // A nested mapping: `body` is called with a reader for it (also when the key is missing).
  void Section(const std::string& key, const std::function<void(YamlReader&)>& body);
  // Throws on any key of the mapping that no Read or Section asked for.
  void RejectUnknownKeys() const;

  bool Has(const std::string& key) const;
  std::string Where(const std::string& key) const;  // "file: path.key"
  const std::string& file() const { return file_; }

 private:
  YAML::Node Get(const std::string& key);
  [[noreturn]] void Fail(const std::string& key, const std::string& expected, const YAML::Node& got) const;

  YAML::Node node_;
  std::string file_, path_;
  std::set<std::string> known_;
};

// Parses YAML text, turning yaml-cpp parse errors into ConfigError naming the file and line.
YAML::Node ParseYamlText(const std::string& text, const std::string& source_name);
// Reads a whole file (ConfigError if it is missing) and parses it.
YAML::Node LoadYamlFile(const std::string& path);
// A node for messages: a scalar's text quoted by QuoteInput ("\"1.5\""), else "a sequence",
// "a mapping" or "nothing".
std::string DescribeYaml(const YAML::Node& node);
using naowalk::QuoteInput;  // sim/quote_input.h

}  // namespace naowalk::sim
