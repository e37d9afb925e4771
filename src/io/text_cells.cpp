#include "io/text_cells.h"

namespace nctd::io {

namespace {

constexpr std::string_view kIdeographicSpace = "\xE3\x80\x80";  // U+3000

bool ascii_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }

}  // namespace

std::string_view trim_spaces(std::string_view s) {
  for (;;) {
    if (!s.empty() && ascii_space(s.front()))
      s.remove_prefix(1);
    else if (s.substr(0, 3) == kIdeographicSpace)
      s.remove_prefix(3);
    else if (!s.empty() && ascii_space(s.back()))
      s.remove_suffix(1);
    else if (s.size() >= 3 && s.substr(s.size() - 3) == kIdeographicSpace)
      s.remove_suffix(3);
    else
      return s;
  }
}

std::string fold_ascii(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (size_t i = 0; i < s.size(); ++i) {
    const auto b = [&](size_t k) { return static_cast<unsigned char>(s[k]); };
    // U+FF01-U+FF3F are EF BC 81-BF, U+FF40-U+FF5E are EF BD 80-9E; each is its ASCII form plus 0xFEE0.
    if (b(i) == 0xEF && i + 2 < s.size() && (b(i + 1) == 0xBC || b(i + 1) == 0xBD)) {
      const unsigned code = 0xFF00u + (b(i + 1) == 0xBC ? 0u : 0x40u) + (b(i + 2) & 0x3Fu);
      if (code >= 0xFF01 && code <= 0xFF5E && (b(i + 2) & 0xC0) == 0x80) {
        char c = static_cast<char>(code - 0xFEE0);
        if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
        out += c;
        i += 2;
        continue;
      }
    }
    char c = s[i];
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    out += c;
  }
  return out;
}

}  // namespace nctd::io
