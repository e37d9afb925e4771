// Road-network travel tables (io/travel_table.h): OSRM table responses in
// seconds, CSV matrices in minutes, and the errors that name the cell, the
// line or the file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>

#include "core/errors.h"
#include "io/travel_table.h"
#include "support/expect_error.h"
#include "support/temp_dir.h"

namespace nctd::io {
namespace {

namespace fs = std::filesystem;

constexpr auto expect_error = &testing::expect_input_error;

void osrm_rejects(const std::string& text, const std::string& path, const std::string& rule) {
  expect_error([&] { parse_osrm_table(text); }, path, rule);
}
void csv_rejects(const std::string& text, const std::string& path, const std::string& rule) {
  expect_error([&] { parse_csv_table(text); }, path, rule);
}

TEST(OsrmTable, DurationsInSecondsBecomeMinutes) {
  const TravelMatrix m = parse_osrm_table(R"({"code": "Ok",
      "durations": [[0, 300, 90], [330, 0, 61.5], [120, 45, 0]],
      "distances": [[0, null, 1], [1, 0, 1], [1, 1, 0]],
      "sources": [{"location": [139.06, 36.39]}], "destinations": [], "fallback_speed_cells": [[0, 1]]})");
  EXPECT_EQ(m, TravelMatrix(3, {0, 5, 1.5, 5.5, 0, 61.5 / 60, 2, 0.75, 0}));  // asymmetric kept; distances ignored
}

TEST(OsrmTable, AnUnreachablePairNamesItsCell) {
  osrm_rejects(R"({"code": "Ok", "durations": [[0, 1, 2], [1, 0, null], [2, 1, 0]]})", "durations[1][2]",
               "null: OSRM found no route from node 1 to node 2");
}

TEST(OsrmTable, AFailedRequestQuotesOsrmsMessage) {
  osrm_rejects(R"({"code": "NoTable", "message": "One of the sources is not routable"})", "code",
               "OSRM answered \"NoTable\", not \"Ok\": \"One of the sources is not routable\"");
  osrm_rejects(R"({"code": "InvalidQuery"})", "code", "\"InvalidQuery\", not \"Ok\": no message");
  osrm_rejects(R"({"durations": [[0]]})", "code", "required");
  osrm_rejects(R"({"code": 200, "durations": [[0]]})", "code", "expected a string, got number 200");
}

TEST(OsrmTable, MalformedDurations) {
  osrm_rejects(R"({"code": "Ok"})", "durations", "required");
  osrm_rejects(R"({"code": "Ok", "durations": {"0": 1}})", "durations", "expected an array, got object");
  osrm_rejects(R"({"code": "Ok", "durations": [[0, "5"], [5, 0]]})", "durations[0][1]",
               "expected a number, got string");
  osrm_rejects(R"({"code": "Ok", "durations": [[0, -5], [5, 0]]})", "durations[0][1]", "must be >= 0 seconds, got -5");
  EXPECT_EQ(parse_osrm_table(R"({"code": "Ok", "durations": [[0, 5], [6e7, 0]]})")(1, 0), 1e6);  // the limit itself
  osrm_rejects(R"({"code": "Ok", "durations": [[0, 5], [6.0001e7, 0]]})", "durations[1][0]",
               "must be at most 60000000 seconds (nctd's limit of 1000000 minutes), got 6.0001e+07");
  osrm_rejects(R"({"code": "Ok", "durations": [[0, 1, 2], [1, 0], [2, 1, 0]]})", "durations[1]",
               "has 2 columns, expected 3");
  osrm_rejects(R"({"code": "Ok", "durations": [[0, 1, 2], [1, 0, 1]]})", "durations[0]", "has 3 columns, expected 2");
  osrm_rejects(R"({"code": "Ok", "durations": []})", "durations", "at least the facility");
  osrm_rejects(R"([1, 2])", "", "expected an OSRM table response (a JSON object), got array");
  osrm_rejects("{\"code\": \"Ok\",\n \"durations\": [[0,]]}", "", "malformed JSON at line 2");
}

TEST(CsvTable, PlainAndWithHeader) {
  const TravelMatrix want(3, {0, 5, 8, 5.5, 0, 4, 8, 4.25, 0});
  EXPECT_EQ(parse_csv_table("0,5,8\n5.5,0,4\n8,4.25,0\n"), want);
  EXPECT_EQ(parse_csv_table("from,facility,a,b\n0,5,8\n5.5,0,4\n8,4.25,0"), want);
  EXPECT_EQ(parse_csv_table(",0,1,2\n0,5,8\n5.5,0,4\n8,4.25,0\n"), want);  // an empty first label is a header too
  // Byte-order mark, CRLF, blank lines and spaces around values are tolerated.
  EXPECT_EQ(parse_csv_table("\xEF\xBB\xBFnode, 0, 1, 2\r\n\r\n 0 , 5,8\r\n5.5,\t0,4\r\n8,4.25,0\r\n\r\n"), want);
  // The diagonal is checked, then taken as 0.
  EXPECT_EQ(parse_csv_table("1,5,8\n5.5,0,4\n8,4.25,0"), want);
}

TEST(CsvTable, BadValuesNameLineAndColumn) {
  csv_rejects("0,5,8\n5,0,x\n8,4,0\n", "line 2, column 3", "not a number: \"x\"");
  csv_rejects("h,a,b\n0,5,8\n5,,4\n8,4,0\n", "line 3, column 2", "not a number: \"\"");
  csv_rejects("0,5,8\n5,0,4 min\n8,4,0\n", "line 2, column 3", "not a number: \"4 min\"");
  csv_rejects("0,5,8\n5,0,4\n8,-4,0\n", "line 3, column 2", "must be >= 0 minutes, got -4");
  csv_rejects("0,5,8\n5,0,nan\n8,4,0\n", "line 2, column 3", "must be a finite number, got nan");
  csv_rejects("0,5,inf\n5,0,1\n8,4,0\n", "line 1, column 3", "must be a finite number, got inf");
  csv_rejects("0,5,8\n5,0,1e999\n8,4,0\n", "line 2, column 3", "number out of range");
  csv_rejects("0,5,8\n5,0,1e300\n8,4,0\n", "line 2, column 3",
              "must be at most 1000000 minutes (nctd's limit), got 1e300");
}

TEST(CsvTable, RaggedAndNonSquareTablesAreRejected) {
  csv_rejects("0,5,8\n5,0\n8,4,0\n", "line 2", "has 2 values, line 1 has 3 (every row must be equally long)");
  csv_rejects("h\n0,5,8\n5,0,4,1\n8,4,0\n", "line 3", "has 4 values, line 2 has 3");
  csv_rejects("0,5,8\n5,0,4\n", "", "has 2 rows of 3 values; a travel table is square");
  csv_rejects("", "", "no rows of travel times");
  csv_rejects("from,facility,a\n\n", "", "no rows of travel times");
}

// Files: the format comes from the content, errors name the file.
class TravelTableFile : public ::testing::Test {
 protected:
  void SetUp() override {
    tmp_ = std::make_unique<testing::TempDir>(std::string("table-") +
                                              ::testing::UnitTest::GetInstance()->current_test_info()->name());
    dir_ = tmp_->path;
  }
  void TearDown() override { tmp_.reset(); }
  std::string write(const std::string& name, const std::string& text) { return tmp_->write(name, text); }
  std::unique_ptr<testing::TempDir> tmp_;
  fs::path dir_;
};

// Day nodes named as a table keys them: "facility", then user ids.
std::vector<std::string> ids(size_t nodes) {
  std::vector<std::string> out = {"facility"};
  for (size_t i = 1; i < nodes; ++i) out.push_back("u" + std::to_string(i));
  return out;
}

TEST_F(TravelTableFile, FormatFollowsTheContentNotTheName) {
  const TravelMatrix want(2, {0, 2, 3, 0});
  EXPECT_EQ(
      load_travel_table(write("table.txt", "  \n {\"code\": \"Ok\", \"durations\": [[0, 120], [180, 0]]}"), ids(2)),
      want);
  EXPECT_EQ(load_travel_table(write("table.json", "0,2\n3,0\n"), ids(2)), want);
}

TEST_F(TravelTableFile, ErrorsNameTheFileAndTheSizeTheDayNeeds) {
  const std::string osrm = write("t.json", R"({"code": "Ok", "durations": [[0, 60], [60, 0]]})");
  expect_error([&] { load_travel_table(osrm, ids(5)); }, osrm,
               "OSRM travel table is 2 x 2; this day needs 5 x 5 (the facility, then its 4 users in the day file's "
               "order)");
  const std::string csv = write("t.csv", "0,1,2\n1,0,2\n2,2,0\n");
  expect_error([&] { load_travel_table(csv, ids(2)); }, csv, "CSV travel table is 3 x 3; this day needs 2 x 2");
  const std::string bad = write("bad.csv", "0,1\n1,zero\n");
  try {
    load_travel_table(bad, ids(2));
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "line 2, column 2: not a number: \"zero\" (in " + bad + ")");
  }
  expect_error([&] { load_travel_table((dir_ / "missing.csv").string(), ids(2)); }, (dir_ / "missing.csv").string(),
               "cannot read");
}

// Issue 34: tables keyed by id, in any order; every id checked.
TEST(IdKeyedTable, LabelledRowsAndColumnsInAnyOrderGiveTheDaysOrder) {
  // The day: facility, a, b. Travel: facility->a 5, facility->b 8, a->facility 5.5, a->b 4, b->facility 8,
  // b->a 4.25.
  const TravelMatrix want(3, {0, 5, 8, 5.5, 0, 4, 8, 4.25, 0});
  const std::vector<std::string> day = {"facility", "a", "b"};
  // Columns b, facility, a; rows a, b, facility; a corner cell.
  EXPECT_EQ(parse_csv_table_for("from\\to,b,facility,a\na,4,5.5,0\nb,0,8,4.25\nfacility,8,0,5\n", day), want);
  // Labelled columns, unlabelled rows in the columns' order (no corner).
  EXPECT_EQ(parse_csv_table_for("b,facility,a\n0,8,4.25\n8,0,5\n4,5.5,0\n", day), want);
  // ... and with a corner cell over unlabelled rows.
  EXPECT_EQ(parse_csv_table_for("from,b,facility,a\n0,8,4.25\n8,0,5\n4,5.5,0\n", day), want);
  // The day-file order: no header, or a header of indices.
  EXPECT_EQ(parse_csv_table_for("0,5,8\n5.5,0,4\n8,4.25,0\n", day), want);
  EXPECT_EQ(parse_csv_table_for(",0,1,2\n0,5,8\n5.5,0,4\n8,4.25,0\n", day), want);
  // A roster-wide table: ids the day does not have are ignored.
  EXPECT_EQ(parse_csv_table_for(",facility,a,z,b\nfacility,0,5,1,8\nz,1,1,0,1\na,5.5,0,1,4\nb,8,4.25,1,0\n", day),
            want);
}

TEST(IdKeyedTable, AHeaderWhoseIdsDoNotMatchTheDayIsRefusedNamingTheMissingOne) {
  const std::vector<std::string> day = {"facility", "a", "b"};
  // Two ids swapped used to be taken in day-file order; now the ids decide, so a typo is caught.
  expect_error([&] { parse_csv_table_for("from,facility,a,c\n0,5,8\n5.5,0,4\n8,4.25,0\n", day); }, "line 1",
               "no column for user \"b\"");
  expect_error([&] { parse_csv_table_for(",facility,a,b\nfacility,0,5,8\nb,8,4.25,0\n", day); }, "",
               "no row for user \"a\"");
  expect_error([&] { parse_csv_table_for(",facility,a,a\nfacility,0,5,8\na,5.5,0,4\n", day); }, "line 1, column 4",
               "column \"a\" again (first at line 1, column 3)");
  expect_error([&] { parse_csv_table_for(",facility,a,b\nfacility,0,5,8\na,5.5,0,4\na,8,4.25,0\n", day); },
               "line 4, column 1", "row \"a\" again");
  expect_error([&] { parse_csv_table_for(",facility,a,b\nfacility,0,5,8\na,5.5,0,x\nb,8,4.25,0\n", day); },
               "line 3, column 4", "not a number: \"x\"");
  expect_error([&] { parse_csv_table_for("0,5\n5,0\n", day); }, "", "this day needs 3 x 3");
}

}  // namespace
}  // namespace nctd::io
