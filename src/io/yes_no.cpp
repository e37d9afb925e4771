#include "io/yes_no.h"

#include <string>

#include "io/text_cells.h"

namespace nctd::io {

std::optional<bool> parse_yes_no(std::string_view cell) {
  const std::string s = fold_ascii(trim_spaces(cell));
  for (const char* yes : {"yes", "y", "true", "1", "はい", "○", "◯"})
    if (s == yes) return true;
  for (const char* no : {"no", "n", "false", "0", "いいえ", "×", "✕"})
    if (s == no) return false;
  return std::nullopt;
}

}  // namespace nctd::io
