#include "io/csv.h"

#include "core/errors.h"
#include "core/utf8.h"

namespace nctd::io {

std::vector<CsvRow> parse_csv(const std::string& input, const std::string& path) {
  std::string_view text(input);
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // UTF-8 BOM
  // UTF-16 (Excel's "Unicode Text", or a BOM FF FE / FE FF) is not Shift-JIS: say which, and what to save instead.
  if (looks_utf16(text))
    throw InputError(path, "the file is UTF-16 (Excel's \"Unicode Text\"), not UTF-8: save it as \"CSV UTF-8\"");
  // Checked first: a Shift-JIS roster (Excel in Japan saves "CSV" so) reached the JSON writer, which threw.
  if (const std::string problem = utf8_problem(text); !problem.empty())
    throw InputError(path, problem + ": the file must be UTF-8 (Shift-JIS? save it as \"CSV UTF-8\")");
  std::vector<CsvRow> rows;
  CsvRow row;
  std::string field;
  int line = 1;
  row.line = 1;
  bool quoted = false, after_quote = false, any = false;
  auto end_field = [&] {
    row.fields.push_back(std::move(field));
    field.clear();
    after_quote = false;
  };
  auto end_row = [&] {
    end_field();
    const bool blank = row.fields.size() == 1 && row.fields[0].empty() && !any;
    if (!blank) rows.push_back(std::move(row));
    row = CsvRow{};
    row.line = line;
    any = false;
  };
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < text.size() && text[i + 1] == '"') {
          field += '"';
          ++i;
        } else {
          quoted = false;
          after_quote = true;
        }
      } else {
        if (c == '\n' || (c == '\r' && (i + 1 >= text.size() || text[i + 1] != '\n'))) ++line;
        field += c;
      }
      continue;
    }
    if (c == ',') {
      end_field();
      any = true;
    } else if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') {
      continue;                           // the \n ends the row
    } else if (c == '\n' || c == '\r') {  // LF, CRLF (above) or a lone CR (Excel for Mac's "CSV (Macintosh)")
      ++line;
      end_row();
    } else if (c == '"' && field.empty() && !after_quote) {
      quoted = true;
      any = true;
    } else if (after_quote) {
      throw InputError(path, "line " + std::to_string(line) +
                                 ": text after a closing quote (a quote inside a "
                                 "quoted field is written \"\")");
    } else {
      field += c;
    }
  }
  if (quoted) throw InputError(path, "line " + std::to_string(row.line) + ": a quoted field is never closed");
  if (!field.empty() || any || !row.fields.empty()) end_row();
  return rows;
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string csv_text_cell(const std::string& text) {
  const bool formula = !text.empty() && std::string_view("=+-@\t\r").find(text[0]) != std::string_view::npos;
  return csv_field(formula ? "'" + text : text);
}

}  // namespace nctd::io
