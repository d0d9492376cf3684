#include "tools/common/summary.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace naowalk::common {

struct Summary::Json {
  nlohmann::ordered_json object = nlohmann::ordered_json::object();
};

namespace {

// The value as one text line: strings as they are, numbers as FormatDouble spells them, the
// rest as compact JSON.
std::string TextOf(const nlohmann::ordered_json& value) {
  if (value.is_string()) return value.get<std::string>();
  if (value.is_number_float()) return FormatDouble(value.get<double>());
  return value.dump();
}

// JSON has no NaN or infinity: nlohmann writes them as null, the one rule (summary.h). Bytes
// that are not UTF-8 in a string (a path) become U+FFFD rather than an exception.
std::string Dump(const nlohmann::ordered_json& value, int indent) {
  return value.dump(indent, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

}  // namespace

Summary::Summary() : json_(std::make_unique<Json>()) {}
Summary::~Summary() = default;
Summary::Summary(const Summary& other) : text_(other.text_), json_(std::make_unique<Json>(*other.json_)) {}
Summary& Summary::operator=(const Summary& other) {
  if (this != &other) {
    text_ = other.text_;
    json_ = std::make_unique<Json>(*other.json_);
  }
  return *this;
}
Summary::Summary(Summary&& other) noexcept = default;
Summary& Summary::operator=(Summary&& other) noexcept = default;

void Summary::Add(const std::string& key, double value) {
  text_.emplace_back(key, FormatDouble(value));
  json_->object[key] = value;
}
void Summary::Add(const std::string& key, long long value) {
  text_.emplace_back(key, std::to_string(value));
  json_->object[key] = value;
}
void Summary::Add(const std::string& key, bool value) {
  text_.emplace_back(key, value ? "true" : "false");
  json_->object[key] = value;
}
void Summary::Add(const std::string& key, const std::string& value) {
  text_.emplace_back(key, value);
  json_->object[key] = value;
}
void Summary::AddHash(const std::string& key, uint64_t hash) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(hash));
  Add(key, std::string(buf));
}
void Summary::Add(const std::string& key, const Summary& object) {
  json_->object[key] = object.json_->object;
  text_.emplace_back(key, Dump(object.json_->object, -1));
}
void Summary::Add(const std::string& key, const std::vector<Summary>& objects) {
  nlohmann::ordered_json array = nlohmann::ordered_json::array();
  for (const Summary& s : objects) array.push_back(s.json_->object);
  text_.emplace_back(key, Dump(array, -1));
  json_->object[key] = std::move(array);
}
void Summary::Add(const std::string& key, const std::vector<double>& numbers) {
  nlohmann::ordered_json array = numbers;
  text_.emplace_back(key, Dump(array, -1));
  json_->object[key] = std::move(array);
}

std::string Summary::ToText() const {
  std::string out;
  for (const auto& [key, text] : text_) out += key + ": " + text + "\n";
  return out;
}

std::string Summary::ToJson() const { return Dump(json_->object, 2) + "\n"; }

Summary Summary::FromJson(const std::string& json_text, const std::string& source) {
  nlohmann::ordered_json parsed;
  try {
    parsed = nlohmann::ordered_json::parse(json_text);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(source + ": expected a JSON object, got text that does not parse (" + e.what() + ")");
  }
  if (!parsed.is_object())
    throw std::runtime_error(source + ": expected a JSON object, got a " + std::string(parsed.type_name()));
  Summary s;
  for (const auto& [key, value] : parsed.items()) s.text_.emplace_back(key, TextOf(value));
  s.json_->object = std::move(parsed);
  return s;
}

std::string JsonArray(const std::vector<Summary>& summaries) {
  nlohmann::ordered_json array = nlohmann::ordered_json::array();
  for (const Summary& s : summaries) array.push_back(s.json_->object);
  return Dump(array, 2) + "\n";
}

}  // namespace naowalk::common
