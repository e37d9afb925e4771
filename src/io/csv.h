#pragma once
// CSV as spreadsheets write it (RFC 4180): fields separated by commas, a
// field in double quotes may hold commas, line breaks and "" for a quote;
// CRLF, LF or CR line ends; a UTF-8 byte-order mark at the start is dropped;
// text that is not UTF-8 is refused with its line and column.
// Written here (some 60 lines): Debian's one CSV library, libcsv, is a C
// callback parser that would need as much glue. Rows keep their line number
// in the file (1-based, the header is line 1), so that errors can name it.
#include <string>
#include <vector>

namespace nctd::io {

struct CsvRow {
  int line = 0;  // where the row starts in the file
  std::vector<std::string> fields;
};

// Every row, blank lines skipped. InputError(path, "line L: ...") for a quote
// that is never closed or text after a closing quote.
std::vector<CsvRow> parse_csv(const std::string& text, const std::string& path);

// One field as written: quoted (with "" for a quote) when it holds a comma, a quote or a line break.
std::string csv_field(const std::string& text);

// A text cell of a CSV meant for spreadsheets (nctd export --format csv): as csv_field, after OWASP's
// defence against CSV injection: a cell starting with =, +, -, @, a tab or a carriage return gets a
// leading ' so that Excel, LibreOffice and Google Sheets show it as text instead of running it as a
// formula (=HYPERLINK(...), =cmd|...). The ' shows in the cell; nctd's readers do not strip it.
std::string csv_text_cell(const std::string& text);

}  // namespace nctd::io
