// Strict reading of YAML mappings for every naowalk configuration file (the world, scenarios,
// walk parameters, noise, the optimiser): unknown or repeated keys are errors, values must have
// the expected type and range, and every message names the file and the key path. Part of the
// naowalk_config target, the one owner of yaml-cpp: this header shows none of it (documents and
// nodes are opaque), so its users neither include nor link yaml-cpp.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "sim/config_error.h"
#include "sim/quote_input.h"

namespace naowalk::sim {

// A YAML node; opaque outside strict_yaml.cc, which wraps yaml-cpp's node in it.
struct YamlNode;

// A parsed YAML document and the file name its messages give; read it with YamlReader.
class YamlDocument {
 public:
  const std::string& source() const { return source_; }

 private:
  friend class YamlReader;
  friend YamlDocument ParseYamlText(const std::string& text, const std::string& source_name);
  YamlDocument(std::shared_ptr<const YamlNode> root, std::string source);

  std::shared_ptr<const YamlNode> root_;
  std::string source_;
};

// Parses YAML text; a syntax error throws ConfigError "<source_name>:<line>: expected valid
// YAML, got a syntax error: ...".
YamlDocument ParseYamlText(const std::string& text, const std::string& source_name);
// Reads a whole file and parses it once; ConfigError "<path>: expected a readable YAML file, got
// no such file" (or "expected a YAML file, got a directory"), or a syntax error as above.
YamlDocument LoadYamlFile(const std::string& path);

// Reads one mapping of a document: the top level, a Section or an entry of a ReadSequence.
// Every ConfigError it throws is one line "<file>: <key path>: expected <what>, got <what>",
// the input quoted by QuoteInput ("\"1.5\"") or named ("a sequence", "a mapping", "nothing").
class YamlReader {
 public:
  // The document's top level, which must be a mapping (or empty, meaning "all defaults")
  // without a key given twice; ConfigError otherwise.
  explicit YamlReader(const YamlDocument& document);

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
  // A sequence of exactly `size` numbers, each in [min, max].
  void Read(const std::string& key, std::vector<double>& value, size_t size, double min, double max);
  // A number, or a digits-only 64-bit integer, that a caller's rule accepts, for a range the
  // caller also checks on values set in code (tools/optimize/optimizer_config.cc): not one, or
  // one `accepts` refuses, throws "<where>: expected <expected>, got <input>".
  void Read(const std::string& key, double& value, const std::string& expected,
            const std::function<bool(double)>& accepts);
  void Read(const std::string& key, int64_t& value, const std::string& expected,
            const std::function<bool(int64_t)>& accepts);
  // A number in [min, max] or the word `word` (a scenario's "params" step): returns whether the
  // word was given; a number goes to `value`. Anything else throws "<where>: expected a number
  // in [min, max] <unit> or <word>, got <input>". A missing key returns false, `value` unchanged.
  bool ReadNumberOr(const std::string& key, const std::string& word, double& value, double min, double max,
                    const char* unit = "");
  // A nested mapping: `body` is called with a reader for it (also when the key is missing, as
  // an empty mapping), and the mapping's unknown keys are rejected after it returns.
  void Section(const std::string& key, const std::function<void(YamlReader&)>& body);
  // A sequence of mappings: `item` is called with a reader for each entry ("key[i]") and its
  // index, and the entry's unknown keys are rejected after it returns. A missing or null key is
  // an empty sequence; anything else but a sequence throws "<where>: expected <expected>, got
  // ...". Returns the number of entries.
  size_t ReadSequence(const std::string& key, const std::string& expected,
                      const std::function<void(YamlReader& item, size_t index)>& item);
  // Throws on any key of the mapping that no Read, Section or ReadSequence asked for.
  void RejectUnknownKeys() const;

  bool Has(const std::string& key) const;           // given, even if null
  std::string Where(const std::string& key) const;  // "file: path.key"
  const std::string& file() const { return file_; }

 private:
  YamlReader(std::shared_ptr<const YamlNode> node, std::string file, std::string path);
  // The key's value, marked known; an undefined node if it is missing.
  YamlNode Get(const std::string& key);
  [[noreturn]] void Fail(const std::string& key, const std::string& expected, const YamlNode& got) const;

  std::shared_ptr<const YamlNode> node_;
  std::string file_, path_;
  std::set<std::string> known_;
};

// Writes a configuration file as YAML (yaml-cpp's emitter: block mappings, quoting where YAML
// needs it) with numbers as FormatDouble spells them, infinities as .inf. Readers above read it
// back to equal values.
class YamlWriter {
 public:
  YamlWriter();
  ~YamlWriter();
  YamlWriter(const YamlWriter&) = delete;
  YamlWriter& operator=(const YamlWriter&) = delete;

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
  struct Emitter;  // yaml-cpp's emitter, in strict_yaml.cc
  std::unique_ptr<Emitter> out_;
};

// The known key nearest to an unknown `key` (edit distance), if it is near enough to be a slip.
std::optional<std::string> NearestKey(const std::string& key, const std::vector<std::string>& known);
// "<where>: expected a known key, got unknown key "stp_x_m"; did you mean step_x_m? (the other
// keys: ...)", or without a near key "<where>: expected one of the keys {...}, got unknown key ...".
std::string UnknownKeyMessage(const std::string& where, const std::string& key, const std::vector<std::string>& known);

using naowalk::QuoteInput;  // sim/quote_input.h

}  // namespace naowalk::sim
