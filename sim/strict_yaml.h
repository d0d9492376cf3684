// Strict reading of YAML mappings for every naowalk configuration file (the world, scenarios,
// walk parameters, noise, the optimiser): unknown or repeated keys are errors, values must have
// the expected type and range, and every message names the file and the key path. Part of the
// naowalk_config target, the one owner of yaml-cpp. Include only from .cc files.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <functional>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "sim/config_error.h"
#include "sim/quote_input.h"

namespace naowalk::sim {

class YamlReader {
 public:
  // `node` must be a mapping (or null, meaning "all defaults") without a key given twice.
  YamlReader(const YAML::Node& node, std::string file, std::string path);

  // Each reader marks its key as known; a missing key leaves `value` unchanged.
  void Read(const std::string& key, double& value, double min, double max, const char* unit = "");
  // A number in (above, max]: the lower end excluded.
  void ReadAbove(const std::string& key, double& value, double above, double max);
  void Read(const std::string& key, int& value, int min, int max);
  void Read(const std::string& key, int64_t& value, int64_t min, int64_t max);
  void Read(const std::string& key, uint64_t& value);  // any unsigned 64-bit integer, digits only
  void Read(const std::string& key, bool& value);
  void Read(const std::string& key, std::string& value, const std::vector<std::string>& allowed = {});
  void Read(const std::string& key, std::vector<std::string>& value);
  void Read(const std::string& key, std::vector<double>& value, size_t size, double min, double max);
  // The raw node of a key (marked known; undefined if missing), for sequences of mappings.
  YAML::Node Node(const std::string& key) { return Get(key); }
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

// Writes a configuration file as YAML (YAML::Emitter: block mappings, quoting where YAML needs
// it) with numbers as FormatDouble spells them, infinities as .inf. Readers above read it back
// to equal values.
class YamlWriter {
 public:
  YamlWriter();
  YamlWriter& Key(const std::string& key, double value);
  YamlWriter& Key(const std::string& key, int value) { return Key(key, static_cast<long long>(value)); }
  YamlWriter& Key(const std::string& key, long long value);
  YamlWriter& Key(const std::string& key, unsigned long long value);
  YamlWriter& Key(const std::string& key, bool value);
  YamlWriter& Key(const std::string& key, const std::string& value);
  YamlWriter& Key(const std::string& key, const char* value) { return Key(key, std::string(value)); }
  YamlWriter& Key(const std::string& key, const std::vector<std::string>& values);  // [a, b]
  // Another writer's document (e.g. WorldConfigToYaml's) nested under `key`.
  YamlWriter& Document(const std::string& key, const std::string& yaml_text);
  // A nested block mapping under `key`, closed by EndMap.
  YamlWriter& BeginMap(const std::string& key);
  YamlWriter& EndMap();
  // A block sequence of one-line mappings: BeginSequence(key), then per entry BeginFlowMap,
  // Key..., EndMap; then EndSequence.
  YamlWriter& BeginSequence(const std::string& key);
  YamlWriter& BeginFlowMap();
  YamlWriter& EndSequence();
  // The document, ending in a newline. Call once, after every map and sequence is closed.
  std::string Finish();

 private:
  YAML::Emitter out_;
};

// The known key nearest to an unknown `key` (edit distance), if it is near enough to be a slip.
std::optional<std::string> NearestKey(const std::string& key, const std::vector<std::string>& known);
// "<where>: expected a known key, got unknown key "stp_x_m"; did you mean step_x_m? (the other
// keys: ...)", or without a near key "<where>: expected one of the keys {...}, got unknown key ...".
std::string UnknownKeyMessage(const std::string& where, const std::string& key, const std::vector<std::string>& known);

// Parses YAML text, turning yaml-cpp parse errors into ConfigError naming the file and line.
YAML::Node ParseYamlText(const std::string& text, const std::string& source_name);
// Reads a whole file (ConfigError if it is missing) and parses it.
YAML::Node LoadYamlFile(const std::string& path);
// A node for messages: a scalar's text quoted by QuoteInput ("\"1.5\""), else "a sequence",
// "a mapping" or "nothing".
std::string DescribeYaml(const YAML::Node& node);
using naowalk::QuoteInput;  // sim/quote_input.h

}  // namespace naowalk::sim
