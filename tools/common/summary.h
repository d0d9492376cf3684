// An ordered list of named results, printed as "key: value" lines and written as JSON.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "sim/format_double.h"
#include "sim/quote_input.h"

namespace naowalk::common {

class Summary {
 public:
  void Add(const std::string& key, double value);
  void Add(const std::string& key, long long value);
  void Add(const std::string& key, int value) { Add(key, static_cast<long long>(value)); }
  void Add(const std::string& key, bool value);
  void Add(const std::string& key, const std::string& value);
  void Add(const std::string& key, const char* value) { Add(key, std::string(value)); }
  void AddHash(const std::string& key, uint64_t hash);           // 16 hex digits, as a string
  void AddRaw(const std::string& key, const std::string& json);  // pre-formatted JSON value

  std::string ToText() const;  // "key: value" lines
  std::string ToJson() const;  // one JSON object, keys in insertion order

 private:
  struct Entry {
    std::string key, text, json;
  };
  std::vector<Entry> entries_;
};

std::string JsonEscape(const std::string& s);
using naowalk::FormatDouble;  // sim/format_double.h: the shortest text that reads back exactly
using naowalk::QuoteInput;    // sim/quote_input.h, header-only: common does not link sim

}  // namespace naowalk::common
