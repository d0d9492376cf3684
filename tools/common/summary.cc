#include "tools/common/summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace naowalk::common {

std::string JsonEscape(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\u%04x", c);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

void Summary::Add(const std::string& key, double value) {
  const std::string t = FormatDouble(value);
  entries_.push_back({key, t, std::isfinite(value) ? t : "null"});
}
void Summary::Add(const std::string& key, long long value) {
  entries_.push_back({key, std::to_string(value), std::to_string(value)});
}
void Summary::Add(const std::string& key, bool value) {
  entries_.push_back({key, value ? "true" : "false", value ? "true" : "false"});
}
void Summary::Add(const std::string& key, const std::string& value) {
  entries_.push_back({key, value, JsonEscape(value)});
}
void Summary::AddHash(const std::string& key, uint64_t hash) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(hash));
  Add(key, std::string(buf));
}
void Summary::AddRaw(const std::string& key, const std::string& json) { entries_.push_back({key, json, json}); }

std::string Summary::ToText() const {
  std::string out;
  for (const auto& e : entries_) out += e.key + ": " + e.text + "\n";
  return out;
}

std::string Summary::ToJson() const {
  std::string out = "{\n";
  for (size_t i = 0; i < entries_.size(); ++i)
    out += "  " + JsonEscape(entries_[i].key) + ": " + entries_[i].json + (i + 1 < entries_.size() ? ",\n" : "\n");
  return out + "}\n";
}

}  // namespace naowalk::common
