// Strict JSON text parsing: positions of syntax errors, paths of duplicate
// keys and out-of-range numbers, and a faithful DOM otherwise.
#include <gtest/gtest.h>

#include "core/errors.h"
#include "core/limits.h"
#include "io/json_text.h"

namespace nctd::io {
namespace {

using nlohmann::json;

InputError error_of(const std::string& text) {
  try {
    parse_json_text(text);
  } catch (const InputError& e) {
    return e;
  }
  return InputError("", "(accepted)");
}

TEST(JsonText, SameDomAsNlohmann) {
  const std::string text = R"({"a": [1, -2, 3.5, "x", true, null, {"b": [[], {}]}], "c": {"d": 18446744073709551615}})";
  EXPECT_EQ(parse_json_text(text), json::parse(text));
  EXPECT_EQ(parse_json_text("42"), json(42));
}

TEST(JsonText, SyntaxErrorGivesLineAndColumn) {
  const InputError e = error_of("{\n  \"a\": 1,,\n}");
  EXPECT_EQ(e.path(), "");
  EXPECT_NE(std::string(e.what()).find("malformed JSON at line 2, column 10"), std::string::npos) << e.what();
}

TEST(JsonText, DuplicateKeyNamesTheObject) {
  EXPECT_EQ(error_of(R"({"a": 1, "a": 2})").what(), std::string("duplicate key \"a\""));
  const InputError e = error_of(R"({"users": [{"id": "x"}, {"id": "y", "task": 1, "task": 2}]})");
  EXPECT_EQ(e.path(), "users[1]");
  // The same key in sibling objects is fine.
  EXPECT_NO_THROW(parse_json_text(R"([{"id": 1}, {"id": 2}])"));
}

TEST(JsonText, OverflowingNumberNamesItsPath) {
  EXPECT_EQ(error_of(R"({"m": [[0, 1], [2, 1e999]]})").path(), "m[1][1]");
  EXPECT_EQ(error_of(R"({"users": [{"task": -1e400}]})").path(), "users[0].task");
  EXPECT_EQ(error_of("[1e999]").path(), "[0]");
}

// Found by the issue 8 review: nlohmann quotes the token it read, so a
// 100,000-digit number made a 100 kB message.
TEST(JsonText, AHugeTokenGivesAShortMessage) {
  const std::string text = "{\"x\": 1" + std::string(100000, '7') + "e99999}";
  const InputError e = error_of(text);
  EXPECT_LT(std::string(e.what()).size(), 400u) << std::string(e.what()).substr(0, 400);
}

// Issue 31: nesting is bounded while parsing (a service request of 100 000 nested objects overflowed the
// stack of whatever recursed over the tree next), with the CLI and the service sharing the one limit.
TEST(JsonText, NestingDeeperThanTheLimitIsRefusedWhileParsing) {
  std::string at_limit = std::string(limits::kMaxJsonDepth, '[') + std::string(limits::kMaxJsonDepth, ']');
  EXPECT_NO_THROW(parse_json_text(at_limit));
  const std::string over = std::string(limits::kMaxJsonDepth + 1, '[') + std::string(limits::kMaxJsonDepth + 1, ']');
  EXPECT_NE(std::string(error_of(over).what()).find("nested deeper than 64 levels"), std::string::npos);
  std::string objects;
  for (int i = 0; i < 100000; ++i) objects += "{\"a\":";
  objects += "1" + std::string(100000, '}');
  const InputError e = error_of(objects);
  EXPECT_EQ(e.path().rfind("a.a.a", 0), 0u) << e.what();
  EXPECT_NE(std::string(e.what()).find("nested deeper than"), std::string::npos);
}

TEST(JsonText, TextThatIsNotUtf8IsRefusedWithItsPosition) {
  EXPECT_STREQ(error_of("{\n  \"name\": \"caf\xe9\"\n}").what(),
               "malformed JSON: not UTF-8 at line 2, column 15 (byte 0xE9); JSON must be UTF-8");
  EXPECT_NE(std::string(error_of(std::string("\xff\xfe{\0}\0", 6)).what()).find("UTF-16"), std::string::npos);
  EXPECT_NE(std::string(error_of(std::string("{\0}\0", 4)).what()).find("UTF-16"), std::string::npos);
  EXPECT_NE(std::string(error_of("\"\xed\xa0\x80\"").what()).find("not UTF-8"), std::string::npos);  // a surrogate
  EXPECT_EQ(parse_json_text("\xEF\xBB\xBF\"\xe3\x81\x82\""), json("\xe3\x81\x82"));  // a BOM, then UTF-8 text
}

TEST(JsonText, DumpReplacesBytesThatAreNotUtf8) {
  const json j = {{"message", "no endpoint GET /\xff"}};
  EXPECT_THROW((void)j.dump(), json::type_error);  // what crashed `nctd serve`
  EXPECT_EQ(dump_json(j), "{\"message\":\"no endpoint GET /\xef\xbf\xbd\"}");
}

}  // namespace
}  // namespace nctd::io
