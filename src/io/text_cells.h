#pragma once
// Small byte-level helpers for spreadsheet cells typed by people (UTF-8, no locale): io/yes_no.h and
// io/attendance.h read their cells through these.
#include <string>
#include <string_view>

namespace nctd::io {

// Without surrounding ASCII white space and ideographic spaces (U+3000, what a Japanese input method types).
std::string_view trim_spaces(std::string_view text);

// ASCII letters lowered, and the fullwidth forms of ASCII (U+FF01-U+FF5E: ＹＥＳ, １) turned into ASCII
// first; every other byte as it is.
std::string fold_ascii(std::string_view text);

}  // namespace nctd::io
