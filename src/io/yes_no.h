#pragma once
// A yes/no cell as people type it into a spreadsheet (nctd import, docs/IMPORT.md): yes/no, y/n, true/false,
// 1/0, はい/いいえ, ○/× (also ◯ U+25EF and ✕ U+2715). ASCII letters in any case, and in their fullwidth forms
// (ＹＥＳ, １), as a Japanese input method types them; surrounding spaces (also the ideographic space U+3000)
// are ignored. Bytes, not locales: the text is UTF-8.
#include <optional>
#include <string_view>

namespace nctd::io {

// true or false for a form above; nullopt for anything else (the empty cell included: the caller decides).
std::optional<bool> parse_yes_no(std::string_view cell);

// The accepted forms, for messages: "yes/no, y/n, true/false, 1/0, はい/いいえ, ○/×".
inline constexpr const char* kYesNoForms = "yes/no, y/n, true/false, 1/0, はい/いいえ, ○/×";

}  // namespace nctd::io
