// An ordered list of named results, printed as "key: value" lines and written as JSON. The JSON
// is nlohmann/json's (Debian nlohmann-json3-dev, header-only, inside summary.cc): every JSON file
// and stream naowalk writes goes through this one writer, so a string is always escaped and a
// number always parses. The one rule for a number that is not finite: JSON has none, so NaN and
// the infinities are written as null (the text lines say nan, inf, -inf).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "sim/format_double.h"
#include "sim/quote_input.h"

namespace naowalk::common {

class Summary {
 public:
  Summary();
  ~Summary();
  Summary(const Summary& other);
  Summary& operator=(const Summary& other);
  Summary(Summary&& other) noexcept;
  Summary& operator=(Summary&& other) noexcept;

  // Each adds one key, after those added before (a key given twice is kept twice in the text
  // and once, the last value, in the JSON).
  void Add(const std::string& key, double value);
  void Add(const std::string& key, long long value);
  void Add(const std::string& key, int value) { Add(key, static_cast<long long>(value)); }
  void Add(const std::string& key, bool value);
  void Add(const std::string& key, const std::string& value);
  void Add(const std::string& key, const char* value) { Add(key, std::string(value)); }
  void AddHash(const std::string& key, uint64_t hash);  // 16 hex digits, as a string
  // A nested object, an array of objects, an array of numbers. Their text line is the value's
  // JSON on one line.
  void Add(const std::string& key, const Summary& object);
  void Add(const std::string& key, const std::vector<Summary>& objects);
  void Add(const std::string& key, const std::vector<double>& numbers);

  std::string ToText() const;  // "key: value" lines
  std::string ToJson() const;  // one JSON object, keys in insertion order, 2-space indent, "\n" last

  // A JSON object as a Summary (every value kept as it was; ToJson writes it back). Throws
  // std::runtime_error "<source>: expected a JSON object, got ..." for text that is not one.
  static Summary FromJson(const std::string& json_text, const std::string& source);

 private:
  friend std::string JsonArray(const std::vector<Summary>& summaries);
  struct Json;  // the JSON object (nlohmann::ordered_json), summary.cc
  std::vector<std::pair<std::string, std::string>> text_;
  std::unique_ptr<Json> json_;
};

// A JSON array of the summaries' objects, as --walks N writes its walks ("\n" last).
std::string JsonArray(const std::vector<Summary>& summaries);

using naowalk::FormatDouble;  // sim/format_double.h: the shortest text that reads back exactly
using naowalk::QuoteInput;    // sim/quote_input.h, header-only: common does not link sim

}  // namespace naowalk::common
