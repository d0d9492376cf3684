#include "tools/protocol/sexp.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace naowalk::protocol {
namespace {

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
bool IsControl(char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; }

}  // namespace

SexpParser::SexpParser(int max_depth) : max_depth_(max_depth) {}

bool SexpParser::Fail(uint32_t offset, const std::string& expected, const std::string& found) {
  error_offset_ = offset;
  error_ = "byte " + std::to_string(offset) + ": expected " + expected + ", found " + found;
  return false;
}

bool SexpParser::Parse(std::string_view text) {
  nodes_.clear();
  open_.clear();
  last_item_.clear();
  error_.clear();
  error_offset_ = 0;
  stray_close_ = false;
  int last_top = -1;
  // Links node `index` after the last item of the innermost open list, or at the top level.
  auto link = [&](int index) {
    if (open_.empty()) {
      if (last_top >= 0) nodes_[static_cast<size_t>(last_top)].next = index;
      last_top = index;
      return;
    }
    int& last = last_item_.back();
    if (last >= 0) {
      nodes_[static_cast<size_t>(last)].next = index;
    } else {
      nodes_[static_cast<size_t>(open_.back())].first_child = index;
    }
    last = index;
  };
  size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    const auto offset = static_cast<uint32_t>(i);
    if (IsSpace(c)) {
      ++i;
    } else if (c == '(') {
      if (static_cast<int>(open_.size()) >= max_depth_)
        return Fail(offset, "lists nested at most " + std::to_string(max_depth_) + " deep", "a deeper list");
      SexpNode node;
      node.is_list = true;
      node.offset = offset;
      nodes_.push_back(node);
      const int index = static_cast<int>(nodes_.size()) - 1;
      link(index);
      open_.push_back(index);
      last_item_.push_back(-1);
      ++i;
    } else if (c == ')') {
      if (open_.empty()) {
        stray_close_ = true;
        return Fail(offset, "\"(\" or the end of the message", "a stray \")\"");
      }
      open_.pop_back();
      last_item_.pop_back();
      ++i;
    } else if (IsControl(c)) {
      return Fail(offset, "printable text", "control byte " + Excerpt(text, i, 1));
    } else {
      if (open_.empty()) return Fail(offset, "\"(\" at the top level", "\"" + Excerpt(text, i) + "\"");
      size_t end = i;
      while (end < text.size() && !IsSpace(text[end]) && text[end] != '(' && text[end] != ')' && !IsControl(text[end]))
        ++end;
      SexpNode node;
      node.atom = text.substr(i, end - i);
      node.offset = offset;
      nodes_.push_back(node);
      link(static_cast<int>(nodes_.size()) - 1);
      i = end;
    }
  }
  if (!open_.empty()) {
    const uint32_t start = nodes_[static_cast<size_t>(open_.back())].offset;
    return Fail(
        static_cast<uint32_t>(text.size()),
        "\")\" to close the list opened at byte " + std::to_string(start) + " (\"" + Excerpt(text, start) + "\")",
        "the end of the message");
  }
  if (nodes_.empty()) return Fail(0, "at least one list", "an empty message");
  return true;
}

std::string_view ListName(const SexpParser& parser, const SexpNode& list) {
  if (!list.is_list || list.first_child < 0) return {};
  const SexpNode& head = parser.node(list.first_child);
  return head.is_list ? std::string_view() : head.atom;
}

std::string Excerpt(std::string_view text, size_t offset, size_t max_bytes) {
  std::string out;
  for (size_t i = offset; i < text.size() && i < offset + max_bytes; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 || c >= 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof(hex), "\\x%02x", c);
      out += hex;
    } else {
      out += static_cast<char>(c);
    }
  }
  if (offset + max_bytes < text.size()) out += "...";
  return out;
}

SexpWriter& SexpWriter::Open(std::string_view name) {
  // Top-level lists follow each other without a separator; inside a list, one space.
  if (depth_ > 0) buffer_ += ' ';
  buffer_ += '(';
  buffer_ += name;
  ++depth_;
  return *this;
}

SexpWriter& SexpWriter::Close() {
  buffer_ += ')';
  if (depth_ > 0) --depth_;
  return *this;
}

SexpWriter& SexpWriter::Atom(std::string_view text) {
  buffer_ += ' ';
  buffer_ += text;
  return *this;
}

SexpWriter& SexpWriter::Integer(long value) {
  char text[24];
  const int n = std::snprintf(text, sizeof(text), " %ld", value);
  buffer_.append(text, static_cast<size_t>(n));
  return *this;
}

SexpWriter& SexpWriter::Fixed(double value, int decimals) {
  char text[48];
  // A value beyond %.Nf's 48 bytes is no perceptor's; it is written as the largest that fits.
  const double v = std::clamp(value, -1e30, 1e30);
  const int n = std::snprintf(text, sizeof(text), " %.*f", decimals, std::isnan(v) ? 0.0 : v);
  buffer_.append(text, static_cast<size_t>(std::min(n, static_cast<int>(sizeof(text)) - 1)));
  return *this;
}

}  // namespace naowalk::protocol
