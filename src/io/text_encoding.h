#pragma once
// Spreadsheets saved in a legacy encoding, converted to UTF-8 before they are
// parsed (`nctd import --encoding cp932`, issue 31 item 14): Excel in Japan
// saves plain "CSV" as Shift-JIS, in Microsoft's form CP932 (Windows-31J: JIS
// X 0208 with NEC's and IBM's extensions). Converted by glibc's iconv (part
// of the C library: no new dependency). UTF-8 stays the default and is never
// guessed: a file is read in the encoding it is said to have.
#include <string>
#include <string_view>

namespace nctd::io {

enum class TextEncoding { Utf8, Cp932 };

// "utf-8" or "cp932".
const char* to_string(TextEncoding encoding);

// The text as UTF-8. Utf8: the text itself, unchecked (the CSV reader checks
// it). Cp932: converted by iconv; a file that starts with a UTF-8 byte-order
// mark is UTF-8 (Excel's "CSV UTF-8") and returned as it is. InputError
// naming `path` for a UTF-16 text, a byte that does not start or continue a
// CP932 character (with its line and column), a text that ends inside a
// character, and a text without a byte-order mark that is valid UTF-8 and
// not ASCII (UTF-8 already: converting it would garble every character).
std::string to_utf8(std::string_view text, TextEncoding encoding, const std::string& path);

}  // namespace nctd::io
