#include "sim/strict_yaml.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "sim/format_double.h"
#include "sim/input_file.h"

namespace naowalk::sim {

struct YamlNode {
  YAML::Node node;
};

namespace {

// A node for messages: a scalar's text quoted by QuoteInput ("\"1.5\""), else "a sequence",
// "a mapping" or "nothing".
std::string DescribeYaml(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsSequence()) return "a sequence";
  if (node.IsMap()) return "a mapping";
  return QuoteInput(node.Scalar());
}

std::shared_ptr<const YamlNode> Wrap(const YAML::Node& node) {
  return std::make_shared<const YamlNode>(YamlNode{node});
}

}  // namespace

YamlDocument::YamlDocument(std::shared_ptr<const YamlNode> root, std::string source)
    : root_(std::move(root)), source_(std::move(source)) {}

YamlDocument ParseYamlText(const std::string& text, const std::string& source_name) {
  try {
    return YamlDocument(Wrap(YAML::Load(text)), source_name);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source_name + ":" + std::to_string(e.mark.line + 1) +
                      ": expected valid YAML, got a syntax error: " + e.msg);
  }
}

YamlDocument LoadYamlFile(const std::string& path) {
  std::string reason;
  const std::optional<std::string> text = ReadInputFile(path, reason);
  if (!text)
    throw ConfigError(path + ": expected " + (reason == "a directory" ? "a" : "a readable") + " YAML file, got " +
                      reason);
  return ParseYamlText(*text, path);
}

YamlReader::YamlReader(const YamlDocument& document) : YamlReader(document.root_, document.source(), "") {}

YamlReader::YamlReader(std::shared_ptr<const YamlNode> node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {
  const YAML::Node& map = node_->node;
  if (map.IsDefined() && !map.IsNull() && !map.IsMap())
    throw ConfigError(file_ + ": " + (path_.empty() ? std::string("top level") : path_) +
                      ": expected a mapping of keys, got " + DescribeYaml(map));
  // yaml-cpp keeps both entries of a repeated key; a reader would see only the first.
  if (map.IsMap()) {
    std::set<std::string> seen;
    for (const auto& item : map)
      if (item.first.IsScalar() && !seen.insert(item.first.Scalar()).second)
        throw ConfigError(Where(item.first.Scalar()) + ": expected each key once, got a duplicate key");
  }
}

std::string YamlReader::Where(const std::string& key) const {
  return file_ + ": " + (path_.empty() ? key : path_ + "." + key);
}

bool YamlReader::Has(const std::string& key) const {
  const YAML::Node& map = node_->node;  // const lookup: never inserts the key
  return map.IsMap() && map[key].IsDefined();
}

YamlNode YamlReader::Get(const std::string& key) {
  known_.insert(key);
  const YAML::Node& map = node_->node;  // const lookup: never inserts the key
  if (!map.IsMap()) return {YAML::Node(YAML::NodeType::Undefined)};
  const YAML::Node value = map[key];
  // A missing key yields an invalid node; hand out a valid undefined one instead.
  if (!value.IsDefined()) return {YAML::Node(YAML::NodeType::Undefined)};
  return {value};
}

void YamlReader::Fail(const std::string& key, const std::string& expected, const YamlNode& got) const {
  throw ConfigError(Where(key) + ": expected " + expected + ", got " + DescribeYaml(got.node));
}

namespace {
bool ParseDouble(const YAML::Node& n, double& out) {
  if (!n.IsScalar()) return false;
  const std::string s = n.Scalar();
  if (s == "inf" || s == ".inf" || s == "+inf" || s == "infinity") {
    out = HUGE_VAL;
    return true;
  }
  if (s == "-inf" || s == "-.inf") {
    out = -HUGE_VAL;
    return true;
  }
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE || std::isnan(v)) return false;
  out = v;
  return true;
}

// A 64-bit integer in decimal digits (an optional sign), nothing else.
bool ParseInt64(const YAML::Node& n, int64_t& out) {
  const std::string s = n.IsScalar() ? n.Scalar() : "";
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || errno == ERANGE) return false;
  out = v;
  return true;
}

std::string Range(double min, double max, const char* unit) {
  return "a number in [" + FormatDouble(min) + ", " + FormatDouble(max) + "]" + (unit && *unit ? " " : "") + unit;
}
}  // namespace

void YamlReader::Read(const std::string& key, double& value, double min, double max, const char* unit) {
  const YAML::Node n = Get(key).node;
  if (!n.IsDefined()) return;
  double v = 0;
  if (!ParseDouble(n, v) || v < min || v > max) Fail(key, Range(min, max, unit), {n});
  value = v;
}

void YamlReader::Read(const std::string& key, int& value, int min, int max) {
  const YAML::Node n = Get(key).node;
  if (!n.IsDefined()) return;
  double v = 0;
  const std::string expected = "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (!ParseDouble(n, v) || v != std::floor(v) || v < min || v > max) Fail(key, expected, {n});
  value = static_cast<int>(v);
}

void YamlReader::ReadAbove(const std::string& key, double& value, double above, double max) {
  const YAML::Node n = Get(key).node;
  if (!n.IsDefined()) return;
  double v = 0;
  if (!ParseDouble(n, v) || !(v > above) || v > max)
    Fail(key, "a number in (" + FormatDouble(above) + ", " + FormatDouble(max) + "]", {n});
  value = v;
}

void YamlReader::Read(const std::string& key, int64_t& value, int64_t min, int64_t max) {
  Read(key, value, "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]",
       [&](int64_t v) { return v >= min && v <= max; });
}

void YamlReader::Read(const std::string& key, uint64_t& value) {
  const YAML::Node n = Get(key).node;
  if (!n.IsDefined()) return;
  const std::string s = n.IsScalar() ? n.Scalar() : "";
  errno = 0;
  const unsigned long long v = std::strtoull(s.c_str(), nullptr, 10);
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos || errno == ERANGE)
    Fail(key, "an unsigned 64-bit integer", {n});
  value = v;
}

void YamlReader::Read(const std::string& key, bool& value) {
  const YAML::Node n = Get(key).node;
  if (!n.IsDefined()) return;
  const std::string s = n.IsScalar() ? n.Scalar() : "";
  if (s == "true")
    value = true;
  else if (s == "false")
    value = false;
  else
    Fail(key, "true or false", {n});
}

void YamlReader::Read(const std::string& key, std::string& value, const std::vector<std::string>& allowed) {
  const YAML::Node n = Get(key).node;
  if (!n.IsDefined()) return;
  if (!n.IsScalar()) Fail(key, "a string", {n});
  if (!allowed.empty()) {
    bool ok = false;
    std::string list;
    for (const auto& a : allowed) {
      ok = ok || a == n.Scalar();
      list += (list.empty() ? "" : "|") + a;
    }
    if (!ok) Fail(key, "one of " + list, {n});
  }
  value = n.Scalar();
}

void YamlReader::Read(const std::string& key, std::vector<std::string>& value) {
  const YAML::Node n = Get(key).node;
  if (!n.IsDefined()) return;
  if (!n.IsSequence()) Fail(key, "a sequence of strings", {n});
  std::vector<std::string> out;
  for (const auto& item : n) {
    if (!item.IsScalar()) Fail(key, "a sequence of strings", {n});
    out.push_back(item.Scalar());
  }
  value = out;
}

void YamlReader::Read(const std::string& key, std::vector<double>& value, size_t size, double min, double max) {
  const YAML::Node n = Get(key).node;
  if (!n.IsDefined()) return;
  const std::string expected =
      "a sequence of " + std::to_string(size) + " numbers in [" + FormatDouble(min) + ", " + FormatDouble(max) + "]";
  if (!n.IsSequence() || n.size() != size) Fail(key, expected, {n});
  std::vector<double> out;
  for (const auto& item : n) {
    double v = 0;
    if (!ParseDouble(item, v) || v < min || v > max) Fail(key, expected, {item});
    out.push_back(v);
  }
  value = out;
}

void YamlReader::Read(const std::string& key, double& value, const std::string& expected,
                      const std::function<bool(double)>& accepts) {
  const YAML::Node n = Get(key).node;
  if (!n.IsDefined()) return;
  double v = 0;
  if (!ParseDouble(n, v) || !accepts(v)) Fail(key, expected, {n});
  value = v;
}

void YamlReader::Read(const std::string& key, int64_t& value, const std::string& expected,
                      const std::function<bool(int64_t)>& accepts) {
  const YAML::Node n = Get(key).node;
  if (!n.IsDefined()) return;
  int64_t v = 0;
  if (!ParseInt64(n, v) || !accepts(v)) Fail(key, expected, {n});
  value = v;
}

bool YamlReader::ReadNumberOr(const std::string& key, const std::string& word, double& value, double min, double max,
                              const char* unit) {
  const YAML::Node n = Get(key).node;
  if (!n.IsDefined()) return false;
  if (n.IsScalar() && n.Scalar() == word) return true;
  double v = 0;
  if (!ParseDouble(n, v) || v < min || v > max) Fail(key, Range(min, max, unit) + " or " + word, {n});
  value = v;
  return false;
}

void YamlReader::Section(const std::string& key, const std::function<void(YamlReader&)>& body) {
  YamlReader sub(Wrap(Get(key).node), file_, path_.empty() ? key : path_ + "." + key);
  body(sub);
  sub.RejectUnknownKeys();
}

size_t YamlReader::ReadSequence(const std::string& key, const std::string& expected,
                                const std::function<void(YamlReader& item, size_t index)>& item) {
  const YAML::Node n = Get(key).node;
  if (!n.IsDefined() || n.IsNull()) return 0;
  if (!n.IsSequence()) Fail(key, expected, {n});
  const std::string path = path_.empty() ? key : path_ + "." + key;
  for (size_t i = 0; i < n.size(); ++i) {
    YamlReader entry(Wrap(n[i]), file_, path + "[" + std::to_string(i) + "]");
    item(entry, i);
    entry.RejectUnknownKeys();
  }
  return n.size();
}

namespace {
// The Levenshtein distance: single-character insertions, deletions and substitutions.
size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t substitute = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      diagonal = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, substitute});
    }
  }
  return row[b.size()];
}
}  // namespace

std::optional<std::string> NearestKey(const std::string& key, const std::vector<std::string>& known) {
  std::optional<std::string> best;
  size_t best_distance = 0;
  for (const std::string& candidate : known) {
    const size_t d = EditDistance(key, candidate);
    if (!best || d < best_distance) {
      best = candidate;
      best_distance = d;
    }
  }
  // A suggestion only for a slip of a few characters, not for any word at all.
  if (!best || best_distance > std::max<size_t>(2, std::min(key.size(), best->size()) / 3)) return std::nullopt;
  return best;
}

std::string UnknownKeyMessage(const std::string& where, const std::string& key, const std::vector<std::string>& known) {
  const std::optional<std::string> nearest = NearestKey(key, known);
  std::string rest;
  for (const std::string& k : known)
    if (k != nearest) rest += (rest.empty() ? "" : ", ") + k;
  if (nearest)
    return where + ": expected a known key, got unknown key " + QuoteInput(key) + "; did you mean " + *nearest +
           "? (the other keys: " + rest + ")";
  return where + ": expected one of the keys {" + rest + "}, got unknown key " + QuoteInput(key);
}

void YamlReader::RejectUnknownKeys() const {
  const YAML::Node& map = node_->node;
  if (!map.IsMap()) return;
  for (const auto& item : map) {
    if (!item.first.IsScalar())
      throw ConfigError(file_ + ": " + (path_.empty() ? std::string("top level") : path_) +
                        ": expected string keys, got a key that is " + DescribeYaml(item.first));
    const std::string key = item.first.Scalar();
    if (!known_.count(key))
      throw ConfigError(UnknownKeyMessage(Where(key), key, std::vector<std::string>(known_.begin(), known_.end())));
  }
}

namespace {
std::string YamlNumber(double v) {
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  return FormatDouble(v);
}
}  // namespace

struct YamlWriter::Emitter {
  YAML::Emitter out;
};

YamlWriter::YamlWriter() : out_(std::make_unique<Emitter>()) { out_->out << YAML::BeginMap; }
YamlWriter::~YamlWriter() = default;

YamlWriter& YamlWriter::Key(const std::string& key, double value) {
  out_->out << YAML::Key << key << YAML::Value << YamlNumber(value);
  return *this;
}
YamlWriter& YamlWriter::Key(const std::string& key, long long value) {
  out_->out << YAML::Key << key << YAML::Value << value;
  return *this;
}
YamlWriter& YamlWriter::Key(const std::string& key, unsigned long long value) {
  out_->out << YAML::Key << key << YAML::Value << value;
  return *this;
}
YamlWriter& YamlWriter::Key(const std::string& key, bool value) {
  out_->out << YAML::Key << key << YAML::Value << (value ? "true" : "false");
  return *this;
}
YamlWriter& YamlWriter::Key(const std::string& key, const std::string& value) {
  out_->out << YAML::Key << key << YAML::Value << value;
  return *this;
}
YamlWriter& YamlWriter::Key(const std::string& key, const std::vector<std::string>& values) {
  out_->out << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const std::string& v : values) out_->out << v;
  out_->out << YAML::EndSeq;
  return *this;
}
YamlWriter& YamlWriter::Document(const std::string& key, const std::string& yaml_text) {
  out_->out << YAML::Key << key << YAML::Value << YAML::Load(yaml_text);
  return *this;
}
YamlWriter& YamlWriter::BeginMap(const std::string& key) {
  out_->out << YAML::Key << key << YAML::Value << YAML::BeginMap;
  return *this;
}
YamlWriter& YamlWriter::EndMap() {
  out_->out << YAML::EndMap;
  return *this;
}
YamlWriter& YamlWriter::BeginSequence(const std::string& key) {
  out_->out << YAML::Key << key << YAML::Value << YAML::BeginSeq;
  return *this;
}
YamlWriter& YamlWriter::BeginFlowMap() {
  out_->out << YAML::Flow << YAML::BeginMap;
  return *this;
}
YamlWriter& YamlWriter::EndSequence() {
  out_->out << YAML::EndSeq;
  return *this;
}
std::string YamlWriter::Finish() {
  out_->out << YAML::EndMap;
  return std::string(out_->out.c_str()) + "\n";
}

}  // namespace naowalk::sim
