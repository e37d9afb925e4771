// nctd import's readers (io/csv.h, io/roster.h): RFC 4180 quoting, BOM and
// CRLF, HH:MM:SS, a good roster giving the day it describes (notes kept
// through the JSON round trip), and a roster with broken rows of many kinds
// reported all at once by file, line and column.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/clock.h"
#include "core/errors.h"
#include "io/csv.h"
#include "io/instance_json.h"
#include "io/roster.h"
#include "io/text_encoding.h"
#include "support/temp_dir.h"

namespace nctd::io {
namespace {

namespace fs = std::filesystem;

using nctd::testing::TempDir;

TEST(Csv, QuotesCommasLineBreaksBomAndCrlf) {
  const std::string text =
      "\xEF\xBB\xBFid,notes\r\n"
      "u1,\"door code 12, ring twice\"\r\n"
      "\r\n"
      "u2,\"says \"\"hello\"\"\nsecond line\"\r\n"
      "u3,\n";
  const std::vector<CsvRow> rows = parse_csv(text, "t.csv");
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0].fields, (std::vector<std::string>{"id", "notes"}));  // the BOM is gone
  EXPECT_EQ(rows[1].fields[1], "door code 12, ring twice");
  EXPECT_EQ(rows[2].fields[1], "says \"hello\"\nsecond line");
  EXPECT_EQ(rows[2].line, 4);  // the blank line 3 is skipped, lines still counted
  EXPECT_EQ(rows[3].line, 6);
  EXPECT_EQ(rows[3].fields, (std::vector<std::string>{"u3", ""}));
  EXPECT_THROW(parse_csv("a,\"open\n", "t.csv"), InputError);
  EXPECT_THROW(parse_csv("a,\"x\"y\n", "t.csv"), InputError);
}

// Issue 31: CR-only line ends (Excel for Mac), bytes that are not UTF-8, and formula cells on the way out.
TEST(Csv, CrOnlyLineEndsUtf8AndFormulaCells) {
  const std::vector<CsvRow> rows = parse_csv("a,b\r1,\"x\ry\"\r2,3\r", "t.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1].fields, (std::vector<std::string>{"1", "x\ry"}));
  EXPECT_EQ(rows[2].line, 4);  // the quoted CR counts as a line
  try {
    parse_csv("a,b\n1,\x82\xa0\n", "t.csv");
    FAIL() << "accepted Shift-JIS";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "t.csv");
    EXPECT_NE(std::string(e.what()).find("not UTF-8 at line 2, column 3 (byte 0x82)"), std::string::npos) << e.what();
  }
  EXPECT_EQ(csv_text_cell("=1+2"), "'=1+2");
  EXPECT_EQ(csv_text_cell("=HYPERLINK(\"a\",\"b\")"), "\"'=HYPERLINK(\"\"a\"\",\"\"b\"\")\"");
  for (const std::string s : {"+1", "-1", "@x", "\tx", "\rx"})
    EXPECT_EQ(csv_text_cell(s).find('\''), s[0] == '\r' ? 1u : 0u) << s;
  EXPECT_EQ(csv_text_cell("Sato"), "Sato");
  EXPECT_EQ(csv_text_cell(""), "");
}

// Review of issue 31: a UTF-16 roster (with either byte-order mark, or none) was told "Shift-JIS?".
TEST(Csv, Utf16RostersAreNamedUtf16) {
  for (const std::string& text : {std::string("\xFF\xFE"
                                              "a\0,\0b\0\n\0",
                                              10),
                                  std::string("\xFE\xFF"
                                              "\0a\0,\0b\0\n",
                                              10),
                                  std::string("a\0,\0b\0\n\0", 8)}) {
    try {
      parse_csv(text, "u16.csv");
      FAIL() << "accepted UTF-16";
    } catch (const InputError& e) {
      EXPECT_EQ(e.path(), "u16.csv");
      const std::string what = e.what();
      EXPECT_NE(what.find("UTF-16"), std::string::npos) << what;
      EXPECT_NE(what.find("save it as \"CSV UTF-8\""), std::string::npos) << what;
      EXPECT_EQ(what.find("Shift-JIS"), std::string::npos) << what;
    }
  }
}

// Issue 31, item 14: `nctd import --encoding cp932` converts Shift-JIS (Microsoft's CP932, as Excel in Japan saves
// plain "CSV") with glibc's iconv; what is not CP932 is named by line, column and byte.
TEST(TextEncoding, Cp932IsConvertedAndWhatIsNotIsNamedByLineAndByte) {
  // "佐藤" (JIS X 0208), "①" (NEC's row 13), "～" (0x8160: U+FF5E in CP932, U+301C in plain Shift_JIS), "髙" (IBM's
  // extension, 0xFBFC), half-width "ｻﾄｳ".
  EXPECT_EQ(
      to_utf8("id,name\r\nu1,\x8d\xb2\x93\xa1\x87\x40\x81\x60\xfb\xfc\xbb\xc4\xb3\r\n", TextEncoding::Cp932, "s.csv"),
      "id,name\r\nu1,佐藤①～髙ｻﾄｳ\r\n");
  EXPECT_EQ(to_utf8("\x8d\xb2", TextEncoding::Utf8, "s.csv"), "\x8d\xb2");       // UTF-8: left to the CSV reader
  EXPECT_EQ(to_utf8("a,b\n1,2\n", TextEncoding::Cp932, "s.csv"), "a,b\n1,2\n");  // ASCII reads the same
  EXPECT_EQ(to_utf8("\xEF\xBB\xBF"
                    "a\n佐藤\n",
                    TextEncoding::Cp932, "s.csv"),
            "\xEF\xBB\xBF"
            "a\n佐藤\n");  // "CSV UTF-8"
  auto refused = [](const std::string& text) -> std::string {
    try {
      to_utf8(text, TextEncoding::Cp932, "s.csv");
    } catch (const InputError& e) {
      EXPECT_EQ(e.path(), "s.csv");
      return e.what();
    }
    ADD_FAILURE() << "accepted as CP932: " << text;
    return "";
  };
  std::string what = refused("a,b\r\n1,\x8d\xb2\r\n2,\x82\x20\r\n");  // a lead byte without its trail byte
  EXPECT_NE(what.find("not CP932 (Shift-JIS) at line 3, column 3 (byte 0x82)"), std::string::npos) << what;
  what = refused("a\n\x80\n");  // no CP932 character
  EXPECT_NE(what.find("at line 2, column 1 (byte 0x80)"), std::string::npos) << what;
  what = refused("a,b\n1,\x8d");  // cut inside a character
  EXPECT_NE(what.find("ends inside a CP932 (Shift-JIS) character at line 2, column 3 (byte 0x8D)"), std::string::npos)
      << what;
  what = refused("id,name\nu1,ok\nu2,佐藤\n");  // UTF-8 without a mark: converting it would garble every character
  EXPECT_NE(what.find("UTF-8 already"), std::string::npos) << what;
  EXPECT_NE(what.find("line 3, column 4"), std::string::npos) << what;
  what =
      refused(std::string("\xFF\xFE"
                          "a\0\n\0",
                          6));
  EXPECT_NE(what.find("UTF-16"), std::string::npos) << what;
}

// The three files of a CP932 roster (tests/data/roster-cp932/, written by Python's 'cp932' codec, CRLF as Excel
// writes them) give exactly the day their UTF-8 twins give; without --encoding the roster is refused, pointing at
// --encoding cp932; an error in a CP932 file is named by file and line, with the cell converted.
TEST(Roster, ACp932RosterGivesTheDayItsUtf8TwinGives) {
  const std::string dir = std::string(NCTD_TEST_DATA) + "/roster-cp932/";
  RosterRequest r;
  r.roster = dir + "roster.csv";
  r.fleet = dir + "fleet.csv";
  r.pairs = dir + "pairs.csv";
  r.facility = "36.3895,139.0634";
  r.name = "cp932";
  r.encoding = TextEncoding::Cp932;
  const InstanceSpec cp932 = import_roster(r);
  RosterRequest u = r;
  u.roster = dir + "utf8-roster.csv";
  u.fleet = dir + "utf8-fleet.csv";
  u.pairs = dir + "utf8-pairs.csv";
  u.encoding = TextEncoding::Utf8;
  const InstanceSpec utf8 = import_roster(u);
  EXPECT_EQ(instance_to_json(cp932).dump(), instance_to_json(utf8).dump());
  ASSERT_EQ(cp932.users.size(), 4u);
  EXPECT_EQ(cp932.users[0].id, "利用者01");
  EXPECT_EQ(cp932.users[2].name, "髙橋 結衣");
  EXPECT_EQ(cp932.users[2].vehicle, "送迎1号");
  EXPECT_EQ(cp932.users[2].notes, "車椅子～玄関まで①");
  EXPECT_EQ(cp932.users[3].name, "ｻﾄｳ ｼﾞﾛｳ");
  ASSERT_EQ(cp932.incompatible.size(), 1u);
  r.encoding = TextEncoding::Utf8;
  try {
    import_roster(r);
    FAIL() << "a CP932 roster read as UTF-8";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("roster.csv"), std::string::npos) << what;
    EXPECT_NE(what.find("not UTF-8 at line 2, column 1 (byte 0x97)"), std::string::npos) << what;
    EXPECT_NE(what.find("--encoding cp932"), std::string::npos) << what;
  }
  TempDir tmp("roster-cp932-bad");
  r.encoding = TextEncoding::Cp932;
  // "多分" (maybe) in CP932 as a wheelchair value: named by line and column, and shown converted.
  r.roster = tmp.write("bad.csv",
                       "id,lat,lng,pickup,arrive_by,task,wheelchair\r\nu1,36.4,139.0,08:30,09:30,3,no\r\n"
                       "u2,36.4,139.0,08:30,09:30,3,\x91\xbd\x95\xaa\r\n");
  r.pairs.clear();
  try {
    import_roster(r);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bad.csv line 3, column wheelchair: \"多分\" is not yes/no"), std::string::npos) << what;
  }
  // "はい" (yes) in CP932 reads as yes (issue 34).
  r.roster = tmp.write(
      "yes.csv", "id,lat,lng,pickup,arrive_by,task,wheelchair\r\nu1,36.4,139.0,08:30,09:30,3,\x82\xcd\x82\xa2\r\n");
  EXPECT_TRUE(import_roster(r).users[0].wheelchair);
}

TEST(Clock, SecondsOnlyWhenAsked) {
  EXPECT_EQ(parse_clock("08:30:30", true), 8 * 60 + 30.5);
  EXPECT_EQ(parse_clock("8:05", true), 8 * 60 + 5.0);
  EXPECT_EQ(parse_clock("08:30:30"), std::nullopt);  // instance files keep SPEC's HH:MM
  EXPECT_EQ(parse_clock("08:30:60", true), std::nullopt);
  EXPECT_EQ(parse_clock("08:3:30", true), std::nullopt);
}

const char* kFleet = "id,wheelchair_seats,normal_seats\ncar1,1,4\ncar2,0,5\n";

TEST(Roster, AGoodRosterGivesTheDayItDescribes) {
  TempDir dir("roster-good");
  RosterRequest r;
  r.roster = dir.write("morning.csv",
                       "\xEF\xBB\xBFname,id,lat,lng,pickup,arrive_by,task,wheelchair,seats,notes\n"
                       "Sato Hanako,u1,36.40,139.07,08:30,09:30,3,no,,\"gate code 41, dog\"\n"
                       "Suzuki Ichiro,u2,36.41,139.05,08:40:30,09:30:00,6,Yes,2,\n"
                       "Takahashi,u3,36.39,139.08,540,600,2,,1,needs a cushion\n");
  r.fleet = dir.write("fleet.csv", kFleet);
  r.pairs = dir.write("pairs.csv", "a,b\nu1,u3\n");
  r.facility = "36.3895, 139.0634";
  const InstanceSpec s = import_roster(r);
  EXPECT_EQ(s.name, "morning");
  EXPECT_EQ(s.coords, CoordKind::LatLng);
  ASSERT_EQ(s.users.size(), 3u);
  EXPECT_EQ(s.users[0].name, "Sato Hanako");
  EXPECT_EQ(s.users[0].notes, "gate code 41, dog");
  EXPECT_EQ(*s.users[1].pickup, 8 * 60 + 40.5);
  EXPECT_EQ(s.users[1].arrive_by, 9 * 60 + 30);
  EXPECT_TRUE(s.users[1].wheelchair);
  EXPECT_EQ(s.users[1].seats, 2);
  EXPECT_EQ(*s.users[2].pickup, 540);  // minutes as a number
  EXPECT_EQ(s.vehicles.size(), 2u);
  EXPECT_EQ(s.incompatible, (std::vector<std::pair<std::string, std::string>>{{"u1", "u3"}}));
  EXPECT_EQ(s.facility->a, 36.3895);
  // The notes survive the instance file.
  EXPECT_EQ(parse_instance(instance_to_json(s)), s);
}

TEST(Roster, EveryBrokenRowOfEveryFileIsReportedAtOnce) {
  TempDir dir("roster-broken");
  RosterRequest r;
  r.roster = dir.write("roster.csv",
                       "id,lat,lng,pickup,arrive_by,task,wheelchair,colour\n"  // line 1: an unknown column
                       "u1,36.40,139.07,08:30,09:30,3,no,red\n"
                       "u2,36.41,abc,08:40,09:30,3,no,blue\n"     // line 3: not a number
                       "u3,36.39,139.08,8:30 AM,09:30,3,no,x\n"   // line 4: not a time
                       "u1,36.39,139.08,08:50,09:30,3,maybe,x\n"  // line 5: duplicate id, bad wheelchair
                       "u5,36.39,139.08,08:50,09:30,-2,no,x\n"    // line 6: negative task
                       "u6,36.39,139.08,08:50\n");                // line 7: too few fields
  r.fleet = dir.write("fleet.csv", "id,wheelchair_seats,normal_seats\ncar1,1,four\n");
  r.pairs = dir.write("pairs.csv", "a,b\nu1,u9\n");
  r.facility = "36.3895";
  r.strict = true;  // without it, colour is kept as extra text (tests/io/test_import_columns.cpp)
  try {
    import_roster(r);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    for (const char* expected :
         {"roster.csv line 1, column colour: unknown column", "roster.csv line 3, column lng: \"abc\" is not a number",
          "roster.csv line 4, column pickup: \"8:30 AM\" is not a time",
          "roster.csv line 5, column id: \"u1\" is also the id on line 2",
          "roster.csv line 5, column wheelchair: \"maybe\"", "roster.csv line 6, column task: \"-2\"",
          "roster.csv line 7: has 4 fields, the header 8", "fleet.csv line 2, column normal_seats: \"four\"",
          "pairs.csv line 2, column b: \"u9\" is no user", "--facility: \"36.3895\" is not LAT,LNG",
          "10 problems, nothing written"})
      EXPECT_NE(m.find(expected), std::string::npos) << "missing: " << expected << "\nin:\n" << m;
  }
}

TEST(Roster, MeaningIsCheckedAsForEveryInstanceNamingTheRosterLine) {
  TempDir dir("roster-meaning");
  RosterRequest r;
  r.roster = dir.write("roster.csv",
                       "id,x,y,pickup,arrive_by,task\n"
                       "u1,1,2,08:30,09:30,3\n"
                       "u2,3,4,09:40,09:30,3\n");  // arrives before it is picked up
  r.fleet = dir.write("fleet.csv", kFleet);
  r.facility = "0,0";
  try {
    import_roster(r);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("roster.csv line 3"), std::string::npos) << e.what();
  }
}

TEST(Roster, MissingColumnsAndEmptyFilesAreNamed) {
  TempDir dir("roster-columns");
  RosterRequest r;
  r.roster = dir.write("roster.csv", "id,lat,pickup,task\nu1,36.4,08:30,3\n");
  r.fleet = dir.write("fleet.csv", "");
  r.facility = "36.3,139.0";
  try {
    import_roster(r);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("column arrive_by: required column missing"), std::string::npos) << m;
    EXPECT_NE(m.find("column lng: required column missing"), std::string::npos) << m;
    EXPECT_NE(m.find("fleet.csv line 1: empty"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace nctd::io
