// One rule for quoting input in error messages, header-only so that every layer (sim, the
// tools' common code, the optimiser) shares it without linking another.
#pragma once

#include <algorithm>
#include <string>

namespace naowalk {

// `text` in double quotes for an error message: its first line, at most 80 bytes (never
// splitting a UTF-8 character), then "..." if anything was left out; other control
// characters show as '?'. A message quoting a whole file would otherwise be the file.
inline std::string QuoteInput(const std::string& text) {
  constexpr size_t kMaxShown = 80;
  size_t end = std::min(text.find_first_of("\r\n"), text.size());
  bool cut = end < text.size();
  if (end > kMaxShown) {
    end = kMaxShown;
    cut = true;
    while (end > 0 && (static_cast<unsigned char>(text[end]) & 0xC0) == 0x80) --end;  // not inside a UTF-8 character
  }
  std::string out = "\"";
  for (size_t i = 0; i < end; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    out += c < 0x20 || c == 0x7f ? '?' : text[i];
  }
  return out + (cut ? "...\"" : "\"");
}

}  // namespace naowalk
