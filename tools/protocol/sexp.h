// SimSpark's S-expressions, both directions: a strict reader and a writer into a reused buffer.
//
// The reader: one message is a run of top-level lists one message is a run of top-level lists
// "(time (now 1.00))(GS ...)...", atoms are runs of printable bytes other than "(" and ")",
// items are separated by whitespace. The tree is kept as a flat array of nodes that point into
// the message text, so a parser that is reused from message to message stops allocating once
// its arrays have grown to the size of a message.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace naowalk::protocol {

struct SexpNode {
  bool is_list = false;
  std::string_view atom;  // the atom's text; empty for a list
  int first_child = -1;   // lists: index of the first item, -1 if empty
  int next = -1;          // index of the next item of the same list (or top level), -1 if last
  uint32_t offset = 0;    // byte offset of the atom or of the list's "(" in the message
};

class SexpParser {
 public:
  // Lists nest at most `max_depth` deep (SimSpark's deepest is 4: See / P / part / pol).
  explicit SexpParser(int max_depth = 16);

  // Parses `text`, which must stay alive while the nodes are read. Returns false on malformed
  // input (an unclosed or stray parenthesis, an atom at the top level, a control byte, lists
  // nested too deep, an empty message); error() then says where and what was found.
  bool Parse(std::string_view text);

  const std::vector<SexpNode>& nodes() const { return nodes_; }
  const SexpNode& node(int index) const { return nodes_[static_cast<size_t>(index)]; }
  int first_top() const { return nodes_.empty() ? -1 : 0; }
  const std::string& error() const { return error_; }
  // After a failed Parse(): the byte where it failed, and whether that was a ")" that closes
  // nothing (rcssserver3d then still acts on the lists before it).
  uint32_t error_offset() const { return error_offset_; }
  bool stray_close() const { return stray_close_; }

 private:
  bool Fail(uint32_t offset, const std::string& expected, const std::string& found);
  int max_depth_;
  std::vector<SexpNode> nodes_;
  std::vector<int> open_;       // the lists being read, innermost last
  std::vector<int> last_item_;  // per open list: its last item so far, -1 if none
  std::string error_;
  uint32_t error_offset_ = 0;
  bool stray_close_ = false;
};

// The first item of a list (its head atom) when that is an atom, else "".
std::string_view ListName(const SexpParser& parser, const SexpNode& list);

// Up to 40 bytes of `text` from `offset`, with non-printable bytes written as \xHH: the
// "found ..." part of a message about malformed input.
std::string Excerpt(std::string_view text, size_t offset, size_t max_bytes = 40);

// Builds one message in a buffer that is reserved once and reused: after the first messages of
// a size, writing allocates nothing. Numbers are printed as rcssserver3d prints them: Fixed2
// with exactly two decimals ("-0.00" included), as printf's %.2f.
class SexpWriter {
 public:
  explicit SexpWriter(size_t reserve_bytes = 8192) { buffer_.reserve(reserve_bytes); }
  void Clear() {
    buffer_.clear();
    depth_ = 0;
  }
  // "(" NAME, with a space before it when it is not the first item of its list.
  SexpWriter& Open(std::string_view name);
  SexpWriter& Close();
  // " TEXT", an atom.
  SexpWriter& Atom(std::string_view text);
  SexpWriter& Integer(long value);
  SexpWriter& Fixed2(double value) { return Fixed(value, 2); }
  SexpWriter& Fixed(double value, int decimals);
  // "(NAME TEXT)", "(NAME X)" and "(NAME X Y Z)" with two decimals.
  SexpWriter& Pair(std::string_view name, std::string_view atom) { return Open(name).Atom(atom).Close(); }
  SexpWriter& Pair2(std::string_view name, double x) { return Open(name).Fixed2(x).Close(); }
  SexpWriter& Triple2(std::string_view name, double x, double y, double z) {
    return Open(name).Fixed2(x).Fixed2(y).Fixed2(z).Close();
  }
  // Appends text as it is (a whole list written elsewhere).
  SexpWriter& Raw(std::string_view text) {
    buffer_ += text;
    return *this;
  }
  std::string_view text() const { return buffer_; }

 private:
  std::string buffer_;
  int depth_ = 0;
};

}  // namespace naowalk::protocol
