#include "io/text_encoding.h"

#include <iconv.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

#include "core/errors.h"
#include "core/utf8.h"

namespace nctd::io {

namespace {

std::string hex_byte(unsigned char c) {
  char hex[8];
  std::snprintf(hex, sizeof hex, "0x%02X", c);
  return hex;
}

// The first offset whose byte is not ASCII; npos when all are.
size_t first_non_ascii(std::string_view text) {
  for (size_t i = 0; i < text.size(); ++i)
    if (static_cast<unsigned char>(text[i]) >= 0x80) return i;
  return std::string_view::npos;
}

}  // namespace

const char* to_string(TextEncoding encoding) { return encoding == TextEncoding::Cp932 ? "cp932" : "utf-8"; }

std::string to_utf8(std::string_view text, TextEncoding encoding, const std::string& path) {
  if (encoding == TextEncoding::Utf8) return std::string(text);
  if (text.substr(0, 3) == "\xEF\xBB\xBF") return std::string(text);  // Excel's "CSV UTF-8": UTF-8 after all
  if (looks_utf16(text))
    throw InputError(path, "the file is UTF-16 (Excel's \"Unicode Text\"), not CP932: save it as \"CSV UTF-8\"");
  const size_t non_ascii = first_non_ascii(text);
  if (non_ascii == std::string_view::npos) return std::string(text);  // ASCII reads the same in both
  if (!invalid_utf8_offset(text))
    throw InputError(path, "the file is UTF-8 already (non-ASCII text from " + line_column_at(text, non_ascii) +
                               " on is valid UTF-8), not CP932: read it without --encoding cp932, or save it with "
                               "a byte-order mark (\"CSV UTF-8\")");
  iconv_t cd = iconv_open("UTF-8", "CP932");
  if (cd == reinterpret_cast<iconv_t>(-1))
    throw InternalError(std::string("iconv cannot convert CP932 to UTF-8 (") + std::strerror(errno) + ")");
  std::unique_ptr<void, int (*)(iconv_t)> close(cd, iconv_close);
  std::string out;
  out.resize(text.size() * 3 + 16);           // a CP932 character of 1 or 2 bytes is at most 3 bytes of UTF-8
  char* in = const_cast<char*>(text.data());  // iconv's signature; it does not write the input
  size_t in_left = text.size();
  char* to = out.data();
  size_t out_left = out.size();
  while (in_left > 0) {
    if (iconv(cd, &in, &in_left, &to, &out_left) != static_cast<size_t>(-1)) continue;
    const size_t at = static_cast<size_t>(in - text.data());
    if (errno == E2BIG) {  // cannot happen with the size above; grown all the same
      const size_t used = static_cast<size_t>(to - out.data());
      out.resize(out.size() * 2);
      to = out.data() + used;
      out_left = out.size() - used;
    } else if (errno == EILSEQ) {
      throw InputError(path, "not CP932 (Shift-JIS) at " + line_column_at(text, at) + " (byte " +
                                 hex_byte(static_cast<unsigned char>(text[at])) + ")");
    } else if (errno == EINVAL) {
      throw InputError(path, "the file ends inside a CP932 (Shift-JIS) character at " + line_column_at(text, at) +
                                 " (byte " + hex_byte(static_cast<unsigned char>(text[at])) + ")");
    } else {
      throw InternalError(std::string("iconv: ") + std::strerror(errno));
    }
  }
  out.resize(static_cast<size_t>(to - out.data()));
  return out;
}

}  // namespace nctd::io
