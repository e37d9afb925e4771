#include "io/json_text.h"

#include <algorithm>
#include <optional>
#include <vector>

#include "core/errors.h"
#include "core/limits.h"
#include "core/utf8.h"
#include "io/json_fields.h"

namespace nctd::io {

using nlohmann::json;

namespace {

// "line L, column C" of the character at byte offset `position` (1-based, as
// nlohmann's SAX reports how many characters it had read).
std::string line_column(const std::string& text, size_t position) {
  size_t line = 1, column = 0;
  for (size_t i = 0; i < position && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 0;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(std::max<size_t>(column, 1));
}

// nlohmann's messages start "[json.exception.parse_error.101] parse error at
// line 1, column 9: "; keep only the reason, we add the position ourselves.
std::string reason_of(const std::string& what) {
  std::string s = what;
  if (auto p = s.find("] "); s.rfind("[json.exception.", 0) == 0 && p != std::string::npos) s = s.substr(p + 2);
  if (s.rfind("parse error", 0) == 0)
    if (auto p = s.find(": "); p != std::string::npos) s = s.substr(p + 2);
  // nlohmann quotes the token it read: a 100,000-digit number would make a
  // 100 kB message.
  constexpr size_t kMaxReason = 200;
  if (s.size() > kMaxReason) s = s.substr(0, kMaxReason) + "... (" + std::to_string(s.size()) + " characters)";
  return s;
}

// Builds the DOM like nlohmann's own parser, and keeps the path of the value
// being read so that errors after tokenising can name it.
class StrictDomBuilder : public nlohmann::json_sax<json> {
 public:
  explicit StrictDomBuilder(const std::string& text) : text_(text) {}

  json& result() { return root_; }
  const std::optional<SyntaxError>& error() const { return error_; }

  bool null() override { return add(json(nullptr)); }
  bool boolean(bool v) override { return add(json(v)); }
  bool number_integer(number_integer_t v) override { return add(json(v)); }
  bool number_unsigned(number_unsigned_t v) override { return add(json(v)); }
  bool number_float(number_float_t v, const string_t&) override { return add(json(v)); }
  bool string(string_t& v) override { return add(json(std::move(v))); }
  bool binary(binary_t& v) override { return add(json::binary(std::move(v))); }
  bool start_object(std::size_t) override { return open(json::object()); }
  bool start_array(std::size_t) override { return open(json::array()); }
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }

  bool key(string_t& k) override {
    Frame& top = stack_.back();
    if (top.container->contains(k)) {
      error_.emplace(current_path(false), "duplicate key \"" + k + "\"");
      return false;
    }
    top.key = k;
    return true;
  }

  bool parse_error(std::size_t position, const std::string&, const nlohmann::detail::exception& ex) override {
    const std::string where = line_column(text_, position);
    if (dynamic_cast<const nlohmann::detail::out_of_range*>(&ex))  // number overflow: the lexer read a whole value
      error_.emplace(current_path(true), reason_of(ex.what()) + " (" + where + "); numbers must be finite");
    else
      error_.emplace("", "malformed JSON at " + where + ": " + reason_of(ex.what()));
    return false;
  }

 private:
  struct Frame {
    json* container;
    std::string key;  // objects: the key of the value being read
  };

  // The path of the open container (with_pending = false) or of the value
  // about to be added to it (with_pending = true).
  std::string current_path(bool with_pending) const {
    std::string path;
    for (size_t f = 0; f < stack_.size(); ++f) {
      const Frame& fr = stack_[f];
      const bool last = f + 1 == stack_.size();
      if (last && !with_pending) break;
      if (fr.container->is_object()) {
        path = path_key(path, fr.key);
      } else {  // an open child is already appended; a pending value is not
        const size_t n = fr.container->size();
        path = path_index(path, last ? n : n - 1);
      }
    }
    return path;
  }

  json* insert(json&& v) {
    if (stack_.empty()) {
      root_ = std::move(v);
      return &root_;
    }
    json& c = *stack_.back().container;
    if (c.is_array()) {
      c.push_back(std::move(v));
      return &c.back();
    }
    return &(c[stack_.back().key] = std::move(v));
  }
  bool add(json&& v) {
    insert(std::move(v));
    return true;
  }
  bool open(json&& empty) {
    if (stack_.size() >= static_cast<size_t>(limits::kMaxJsonDepth)) {  // before the tree is any deeper
      error_.emplace(current_path(true), "nested deeper than " + std::to_string(limits::kMaxJsonDepth) +
                                             " levels of arrays and objects (nctd's limit)");
      return false;
    }
    // Pointers stay valid: a parent grows only after this child is closed.
    stack_.push_back({insert(std::move(empty)), {}});
    return true;
  }
  bool close() {
    stack_.pop_back();
    return true;
  }

  const std::string& text_;
  json root_;
  std::vector<Frame> stack_;
  std::optional<SyntaxError> error_;
};

}  // namespace

json parse_json_text(const std::string& text) {
  // UTF-16 (as Windows tools save "Unicode" text) starts with its byte-order mark, or has a zero byte beside ASCII.
  if (looks_utf16(text)) throw SyntaxError("", "malformed JSON: the text is UTF-16; JSON must be UTF-8");
  if (const std::string problem = utf8_problem(text); !problem.empty())
    throw SyntaxError("", "malformed JSON: " + problem + "; JSON must be UTF-8");
  StrictDomBuilder builder(text);
  const bool ok = json::sax_parse(text, &builder);
  if (builder.error()) throw *builder.error();
  if (!ok) throw SyntaxError("", "malformed JSON");  // defensive: every failure reports above
  return std::move(builder.result());
}

std::string dump_json(const json& j, int indent) { return j.dump(indent, ' ', false, json::error_handler_t::replace); }

}  // namespace nctd::io
