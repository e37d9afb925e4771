// Issue 34, "Real spreadsheets are refused": nctd import keeps the columns it does not read as extra text (or
// refuses them with --strict), reads yes/no as people type it, and keeps a day's users by the days column and
// --date; a roster without the new columns gives the very day it gave before (tests/data/roster-golden/).
#include <gtest/gtest.h>

#include <string>

#include "core/errors.h"
#include "io/attendance.h"
#include "io/instance_json.h"
#include "io/json_text.h"
#include "io/roster.h"
#include "io/yes_no.h"
#include "support/temp_dir.h"
#include "support/test_support.h"

namespace nctd::io {
namespace {

using nctd::testing::TempDir;

TEST(YesNo, EveryFormInAnyCaseWithSpacesAndFullwidth) {
  for (const char* yes : {"yes", "YES", "Yes", "y", "Y", "true", "True", "TRUE", "1", "はい", "○", "◯", " yes ",
                          "\tY\t", "　はい　", "ＹＥＳ", "ｙｅｓ", "１", "Ｔｒｕｅ"})
    EXPECT_EQ(parse_yes_no(yes), true) << yes;
  for (const char* no : {"no", "NO", "No", "n", "N", "false", "FALSE", "0", "いいえ", "×", "✕", " no", "ｎｏ", "０"})
    EXPECT_EQ(parse_yes_no(no), false) << no;
  for (const char* neither : {"", " ", "maybe", "yes!", "ye", "2", "-1", "x", "X", "有", "yes no", "○×", "truee"})
    EXPECT_EQ(parse_yes_no(neither), std::nullopt) << neither;
}

Date day(int y, unsigned m, unsigned d) {
  return Date{std::chrono::year(y), std::chrono::month(m), std::chrono::day(d)};
}

TEST(Attendance, WeekdaysInEnglishAndJapaneseAndDates) {
  // 2026-12-21 is a Monday.
  const Date mon = day(2026, 12, 21), tue = day(2026, 12, 22), wed = day(2026, 12, 23), fri = day(2026, 12, 25),
             sun = day(2026, 12, 27);
  std::string why;
  for (const char* cell :
       {"mon wed fri", "Mon,Wed,Fri", "MON; wed ;fri", "monday wednesday friday", "月水金", "月・水・金", "月、水、金",
        "月曜日 水曜 金曜日", "月曜水曜金曜", "mon 水 fri", "ｍｏｎ　ｗｅｄ　ｆｒｉ"}) {
    const auto a = parse_attendance(cell, why);
    ASSERT_TRUE(a) << cell << ": " << why;
    EXPECT_TRUE(a->attends(mon)) << cell;
    EXPECT_FALSE(a->attends(tue)) << cell;
    EXPECT_TRUE(a->attends(wed)) << cell;
    EXPECT_TRUE(a->attends(fri)) << cell;
    EXPECT_FALSE(a->attends(sun)) << cell;
  }
  const auto sunday = parse_attendance("日", why);
  ASSERT_TRUE(sunday);
  EXPECT_TRUE(sunday->attends(sun));
  EXPECT_FALSE(sunday->attends(mon));
  for (const char* cell : {"2026-12-24;2026-12-28", "2026-12-24 2026-12-28", "2026/12/24,2026/12/28"}) {
    const auto a = parse_attendance(cell, why);
    ASSERT_TRUE(a) << cell << ": " << why;
    EXPECT_TRUE(a->attends(day(2026, 12, 24))) << cell;
    EXPECT_TRUE(a->attends(day(2026, 12, 28))) << cell;
    EXPECT_FALSE(a->attends(day(2026, 12, 25))) << cell;  // Christmas Day: a Friday, not listed
    EXPECT_FALSE(a->attends(day(2027, 12, 24))) << cell;
  }
  const auto both = parse_attendance("tue 2026-12-24", why);  // every Tuesday, and that Thursday
  ASSERT_TRUE(both);
  EXPECT_TRUE(both->attends(tue));
  EXPECT_TRUE(both->attends(day(2026, 12, 24)));
  EXPECT_FALSE(both->attends(day(2026, 12, 31)));
  const auto empty = parse_attendance("  ", why);
  ASSERT_TRUE(empty);
  EXPECT_TRUE(empty->every_day());
  EXPECT_TRUE(empty->attends(sun));
}

TEST(Attendance, WhatIsNeitherAWeekdayNorADateIsNamed) {
  for (const auto& [cell, token] :
       {std::pair{"mon tues", "tues"}, std::pair{"2026-02-30", "2026-02-30"}, std::pair{"月火曜x", "月火曜x"},
        std::pair{"every day", "every"}, std::pair{"26-12-24", "26-12-24"}, std::pair{"2026-12-24-", "2026-12-24-"},
        std::pair{"2026-12/24", "2026-12/24"}, std::pair{"曜", "曜"}}) {
    std::string why;
    EXPECT_FALSE(parse_attendance(cell, why)) << cell;
    EXPECT_NE(why.find("\"" + std::string(token) + "\" is neither a weekday"), std::string::npos)
        << cell << ": " << why;
    EXPECT_NE(why.find("YYYY-MM-DD"), std::string::npos) << why;
  }
  EXPECT_EQ(format_date(*parse_date("2026/1/5")), "2026-01-05");
  EXPECT_EQ(weekday_name(*parse_date("2026-12-24")), "Thu");
  EXPECT_FALSE(parse_date("2027-02-29"));
  EXPECT_TRUE(parse_date("2028-02-29"));
}

// The day files in tests/data/roster-golden/ were written by nctd import before issue 34 (commit e5acaf5): the
// same rosters give them byte for byte now.
TEST(Roster, ARosterWithoutTheNewColumnsGivesTheDayItGaveBefore) {
  const std::string data = std::string(NCTD_TEST_DATA) + "/";
  const std::string golden = data + "roster-golden/";
  struct Case {
    std::string roster, fleet, pairs, facility, name, day;
    Direction direction = Direction::Pickup;
  };
  const std::string ex = std::string(NCTD_SOURCE_DIR) + "/examples/roster/";
  const Case cases[] = {
      {ex + "roster.csv", ex + "fleet.csv", ex + "pairs.csv", "36.3895,139.0634", "", "example-day.json"},
      {data + "roster-cp932/utf8-roster.csv", data + "roster-cp932/utf8-fleet.csv",
       data + "roster-cp932/utf8-pairs.csv", "36.3895,139.0634", "cp932", "cp932-twin-day.json"},
      {golden + "plain-roster.csv", golden + "plain-fleet.csv", golden + "plain-pairs.csv", "0,0", "",
       "plain-day.json"},
      {golden + "dropoff-roster.csv", golden + "plain-fleet.csv", "", "0,0", "", "dropoff-day.json",
       Direction::Dropoff},
  };
  for (const Case& c : cases) {
    for (const bool strict : {false, true}) {
      RosterRequest r;
      r.roster = c.roster;
      r.fleet = c.fleet;
      r.pairs = c.pairs;
      r.facility = c.facility;
      r.name = c.name;
      r.direction = c.direction;
      r.strict = strict;
      RosterImportNotes notes;
      const InstanceSpec spec = import_roster(r, &notes);
      EXPECT_EQ(instance_to_json(spec).dump(2) + "\n", testing::read_file(golden + c.day)) << c.day;
      EXPECT_TRUE(notes.lines.empty()) << c.day << ": " << notes.lines.front();
      EXPECT_TRUE(notes.roster_extra.empty() && notes.fleet_extra.empty()) << c.day;
    }
  }
}

const char* kFleet = "id,wheelchair_seats,normal_seats\ncar1,1,4\ncar2,0,5\n";

// A dispatcher's roster: a byte-order mark, Japanese names and headers, HH:MM:SS, and columns nobody planned for.
const char* kDispatcherRoster =
    "\xEF\xBB\xBFid,name,lat,lng,pickup,arrive_by,task,wheelchair,notes,Address,phone,備考, \r\n"
    "u1,佐藤 花子,36.40,139.07,08:30:00,09:30,3,はい,gate code 41,前橋市大手町1-1,027-000-0001,要介護2,\r\n"
    "u2,鈴木 一郎,36.41,139.05,08:40:30,09:30:00,6,いいえ,,\"高崎市, 東町3\",,,\r\n"
    "u3,Takahashi,36.39,139.08,08:50,09:30,2,×,cushion,,090-1111-2222,,\r\n";

TEST(Roster, ColumnsNobodyPlannedForAreKeptAsExtraTextThroughTheInstanceFile) {
  TempDir dir("roster-extra");
  RosterRequest r;
  r.roster = dir.write("roster.csv", kDispatcherRoster);
  r.fleet = dir.write("fleet.csv",
                      "id,wheelchair_seats,normal_seats,driver,plate\ncar1,1,4,田中 次郎,群馬 500 あ 12\n"
                      "car2,0,5,,\n");
  r.facility = "36.3895,139.0634";
  RosterImportNotes notes;
  const InstanceSpec s = import_roster(r, &notes);
  ASSERT_EQ(s.users.size(), 3u);
  EXPECT_EQ(s.users[0].name, "佐藤 花子");
  EXPECT_TRUE(s.users[0].wheelchair);
  EXPECT_FALSE(s.users[1].wheelchair);
  EXPECT_FALSE(s.users[2].wheelchair);
  EXPECT_EQ(*s.users[1].pickup, 8 * 60 + 40.5);
  EXPECT_EQ(s.users[0].notes, "gate code 41");  // notes is a column nctd reads
  using Extra = std::map<std::string, std::string>;
  EXPECT_EQ(s.users[0].extra, (Extra{{"Address", "前橋市大手町1-1"}, {"phone", "027-000-0001"}, {"備考", "要介護2"}}));
  EXPECT_EQ(s.users[1].extra, (Extra{{"Address", "高崎市, 東町3"}}));  // empty cells are left out
  EXPECT_EQ(s.users[2].extra, (Extra{{"phone", "090-1111-2222"}}));
  EXPECT_EQ(s.vehicles[0].driver, "田中 次郎");
  EXPECT_EQ(s.vehicles[0].extra, (Extra{{"plate", "群馬 500 あ 12"}}));
  EXPECT_TRUE(s.vehicles[1].driver.empty() && s.vehicles[1].extra.empty());
  // As headed, in file order; the last, unnamed and empty column is no column.
  EXPECT_EQ(notes.roster_extra, (std::vector<std::string>{"Address", "phone", "備考"}));
  EXPECT_EQ(notes.fleet_extra, (std::vector<std::string>{"plate"}));
  ASSERT_EQ(notes.lines.size(), 1u);
  EXPECT_EQ(
      notes.lines[0],
      "kept as extra text (not read by nctd; --strict refuses unknown columns): roster.csv: Address, phone, 備考; "
      "fleet.csv: plate");
  // Through the instance file and back, unchanged; as an object of texts.
  const nlohmann::json j = instance_to_json(s);
  EXPECT_EQ(j["users"][0]["extra"]["phone"], "027-000-0001");
  EXPECT_EQ(j["vehicles"][0]["driver"], "田中 次郎");
  EXPECT_FALSE(j["vehicles"][1].contains("extra"));
  EXPECT_FALSE(j.contains("date"));
  EXPECT_EQ(parse_instance(parse_json_text(j.dump())), s);
}

// A kept column close to one nctd reads is likely a typo: the line says which (the day has no wheelchair user).
TEST(Roster, AKeptColumnNearAKnownOneIsPointedOut) {
  TempDir dir("roster-typo");
  RosterRequest r;
  r.roster =
      dir.write("roster.csv", "id,x,y,pickup,arrive_by,task,Wheelchiar,day,tel\nu1,1,1,08:30,09:30,1,yes,mon,1\n");
  r.fleet = dir.write("fleet.csv", "id,wheelchair_seat,normal_seats,wheelchair_seats\ncar1,1,4,1\n");
  r.facility = "0,0";
  RosterImportNotes notes;
  const InstanceSpec s = import_roster(r, &notes);
  EXPECT_FALSE(s.users[0].wheelchair);
  EXPECT_EQ(s.users[0].extra.at("Wheelchiar"), "yes");
  ASSERT_EQ(notes.lines.size(), 1u);
  EXPECT_EQ(notes.lines[0],
            "kept as extra text (not read by nctd; --strict refuses unknown columns): roster.csv: Wheelchiar "
            "(wheelchair?), day (days?), tel; fleet.csv: wheelchair_seat (wheelchair_seats?)");
}

TEST(Roster, StrictRefusesEveryUnknownColumnByName) {
  TempDir dir("roster-strict");
  RosterRequest r;
  r.roster = dir.write("roster.csv", kDispatcherRoster);
  r.fleet = dir.write("fleet.csv", "id,wheelchair_seats,normal_seats,plate,driver\ncar1,1,4,x,Ito\n");
  r.facility = "36.3895,139.0634";
  r.strict = true;
  try {
    import_roster(r);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    for (const char* expected :
         {"roster.csv line 1, column address: unknown column (known: id, name, lat", "column phone: unknown column",
          "column 備考: unknown column", "roster.csv line 1, column #13: unknown column",
          "fleet.csv line 1, column plate: unknown column", "5 problems, nothing written"})
      EXPECT_NE(m.find(expected), std::string::npos) << "missing: " << expected << "\nin:\n" << m;
    EXPECT_EQ(m.find("column driver"), std::string::npos) << m;  // a column of the fleet now
  }
}

// A time column of the other direction is never kept: the roster is for the other --direction (or mixes both).
TEST(Roster, TheOtherDirectionsTimesAreNeverKept) {
  TempDir dir("roster-direction");
  RosterRequest r;
  r.roster = dir.write("am.csv", "id,x,y,pickup,arrive_by,task,Dropoff\nu1,1,1,08:30,09:30,1,15:00\n");
  r.fleet = dir.write("fleet.csv", kFleet);
  r.facility = "0,0";
  try {
    import_roster(r);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("am.csv line 1, column dropoff: unknown column: a time of the other "
                                         "--direction"),
              std::string::npos)
        << e.what();
  }
}

TEST(Roster, ExtraColumnsHeadedTwiceOrValuesWithoutAHeaderAreRefused) {
  TempDir dir("roster-extra-bad");
  RosterRequest r;
  r.roster = dir.write("roster.csv",
                       "id,x,y,pickup,arrive_by,task,phone,Phone,\n"
                       "u1,1,2,08:30,09:30,3,1,2,\n"
                       "u2,1,2,08:30,09:30,3,1,2,stray\n");
  r.fleet = dir.write("fleet.csv", kFleet);
  r.facility = "0,0";
  try {
    import_roster(r);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("roster.csv line 1, column Phone: appears twice in the header"), std::string::npos) << m;
    EXPECT_NE(m.find("roster.csv line 3, column #9: \"stray\" is in a column without a header"), std::string::npos)
        << m;
  }
}

TEST(Roster, EveryYesNoFormReadsAndAnythingElseIsNamedWithTheFormsAccepted) {
  TempDir dir("roster-yes-no");
  const std::string yes[] = {"yes", "Y", "TRUE", "1", "はい", "○", "◯", "ＹＥＳ"};
  const std::string no[] = {"No", "n", "false", "0", "いいえ", "×", "", " no "};
  std::string roster = "id,x,y,pickup,arrive_by,task,wheelchair\n";
  for (size_t i = 0; i < 8; ++i) {
    roster += "y" + std::to_string(i) + ",1,1,08:30,09:30,1," + yes[i] + "\n";
    roster += "n" + std::to_string(i) + ",1,1,08:30,09:30,1," + no[i] + "\n";
  }
  RosterRequest r;
  r.roster = dir.write("roster.csv", roster);
  r.fleet = dir.write("fleet.csv", "id,wheelchair_seats,normal_seats\nbig,10,10\n");
  r.facility = "0,0";
  const InstanceSpec s = import_roster(r);
  ASSERT_EQ(s.users.size(), 16u);
  for (const UserSpec& u : s.users) EXPECT_EQ(u.wheelchair, u.id[0] == 'y') << u.id;
  r.roster = dir.write("bad.csv", "id,x,y,pickup,arrive_by,task,wheelchair\nu1,1,1,08:30,09:30,1,Maybe\n");
  try {
    import_roster(r);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv line 2, column wheelchair: \"Maybe\" is not yes/no (accepted: "
                                         "yes/no, y/n, true/false, 1/0, はい/いいえ, ○/×)"),
              std::string::npos)
        << e.what();
  }
}

// 2026-12-24 is a Thursday.
const char* kWeekRoster =
    "id,x,y,pickup,arrive_by,task,days\n"
    "mon,1,1,08:30,09:30,1,mon wed fri\n"
    "thu,1,2,08:30,09:30,1,\"Tue,Thu\"\n"
    "jp,2,1,08:30,09:30,1,月木\n"
    "xmas,2,2,08:30,09:30,1,2026-12-24;2026-12-28\n"
    "other,3,1,08:30,09:30,1,2026-12-25\n"
    "always,3,3,08:30,09:30,1,\n";

TEST(Roster, DateKeepsTheUsersWhoComeThatDayByWeekdayOrDate) {
  TempDir dir("roster-days");
  RosterRequest r;
  r.roster = dir.write("week.csv", kWeekRoster);
  r.fleet = dir.write("fleet.csv", kFleet);
  r.pairs = dir.write("pairs.csv", "a,b\nmon,thu\nthu,jp\n");
  r.facility = "0,0";
  r.date = "2026-12-24";
  RosterImportNotes notes;
  InstanceSpec s = import_roster(r, &notes);
  std::vector<std::string> ids;
  for (const UserSpec& u : s.users) ids.push_back(u.id);
  EXPECT_EQ(ids, (std::vector<std::string>{"thu", "jp", "xmas", "always"}));
  EXPECT_EQ(s.date, "2026-12-24");
  EXPECT_EQ(s.name, "week-2026-12-24");
  // The pair with a user who does not come is not the day's.
  EXPECT_EQ(s.incompatible, (std::vector<std::pair<std::string, std::string>>{{"thu", "jp"}}));
  EXPECT_EQ(notes.listed, 6u);
  EXPECT_EQ(notes.absent, 2u);
  ASSERT_EQ(notes.lines.size(), 1u);
  EXPECT_EQ(notes.lines[0], "--date 2026-12-24 (Thu): 4 of 6 users come that day; 2 left out");
  const nlohmann::json j = instance_to_json(s);
  EXPECT_EQ(j["date"], "2026-12-24");
  EXPECT_EQ(parse_instance(j), s);

  r.date = "2026-12-21";  // a Monday
  r.name = "monday";
  s = import_roster(r, &notes);
  ids.clear();
  for (const UserSpec& u : s.users) ids.push_back(u.id);
  EXPECT_EQ(ids, (std::vector<std::string>{"mon", "jp", "always"}));
  EXPECT_EQ(s.name, "monday");
  EXPECT_EQ(s.date, "2026-12-21");
  EXPECT_TRUE(s.incompatible.empty());

  // Without --date: everyone, and a note that --date would filter.
  r.date.clear();
  s = import_roster(r, &notes);
  EXPECT_EQ(s.users.size(), 6u);
  EXPECT_TRUE(s.date.empty());
  EXPECT_EQ(s.incompatible.size(), 2u);
  ASSERT_EQ(notes.lines.size(), 1u);
  EXPECT_NE(notes.lines[0].find("week.csv has a days column: every user kept; --date YYYY-MM-DD"), std::string::npos)
      << notes.lines[0];

  // --date and no days column: everyone comes, and the note says so.
  r.roster = dir.write("plain.csv", "id,x,y,pickup,arrive_by,task\nu1,1,1,08:30,09:30,1\n");
  r.pairs.clear();
  r.date = "2026-12-24";
  s = import_roster(r, &notes);
  EXPECT_EQ(s.users.size(), 1u);
  EXPECT_EQ(s.date, "2026-12-24");
  ASSERT_EQ(notes.lines.size(), 1u);
  EXPECT_EQ(notes.lines[0], "--date 2026-12-24: plain.csv has no days column; every user comes");
}

TEST(Roster, BadDaysCellsABadDateAndAnEmptyDayAreNamed) {
  TempDir dir("roster-days-bad");
  RosterRequest r;
  r.roster = dir.write("roster.csv",
                       "id,x,y,pickup,arrive_by,task,days\n"
                       "u1,1,1,08:30,09:30,1,mon\n"
                       "u2,1,1,08:30,09:30,1,mon funday\n"
                       "u3,1,1,08:30,09:30,1,2026-13-01\n");
  r.fleet = dir.write("fleet.csv", kFleet);
  r.facility = "0,0";
  r.date = "24.12.2026";
  try {
    import_roster(r);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    for (const char* expected :
         {"--date: \"24.12.2026\" is not a date (YYYY-MM-DD)",
          "roster.csv line 3, column days: \"mon funday\": \"funday\" is neither a weekday",
          "roster.csv line 4, column days: \"2026-13-01\": \"2026-13-01\" is neither", "3 problems"})
      EXPECT_NE(m.find(expected), std::string::npos) << "missing: " << expected << "\nin:\n" << m;
  }
  r.roster = dir.write("mondays.csv", "id,x,y,pickup,arrive_by,task,days\nu1,1,1,08:30,09:30,1,月\n");
  r.date = "2026-12-24";
  try {
    import_roster(r);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--date 2026-12-24 (Thu): no user of mondays.csv comes that day"),
              std::string::npos)
        << e.what();
  }
}

TEST(InstanceJson, ExtraDriverAndDateAreOptionalAndChecked) {
  const std::string base = R"({"format": "nctd-instance/1", "name": "x", "facility": {"x": 0, "y": 0},
    "users": [{"id": "a", "x": 1, "y": 0, "pickup": "08:00", "arrive_by": "09:00", "task": 1, USER}],
    "vehicles": [{"id": "v", "wheelchair_seats": 0, "normal_seats": 2 VEHICLE}] TOP})";
  const auto day = [&](const std::string& user, const std::string& vehicle, const std::string& top) {
    std::string s = base;
    s.replace(s.find("USER"), 4, user.empty() ? "\"wheelchair\": false" : user);
    s.replace(s.find("VEHICLE"), 7, vehicle);
    s.replace(s.find("TOP"), 3, top);
    return parse_json_text(s);
  };
  // Old files, without any of them, read as before.
  const InstanceSpec old = parse_instance(day("", "", ""));
  EXPECT_TRUE(old.users[0].extra.empty() && old.vehicles[0].driver.empty() && old.date.empty());
  const InstanceSpec s =
      parse_instance(day(R"("extra": {"address": "1-1 Ote", "電話": "027"})",
                         R"(, "driver": "Ito", "extra": {"plate": "12"})", R"(, "date": "2026-12-24")"));
  EXPECT_EQ(s.users[0].extra.at("電話"), "027");
  EXPECT_EQ(s.vehicles[0].driver, "Ito");
  EXPECT_EQ(s.vehicles[0].extra.at("plate"), "12");
  EXPECT_EQ(s.date, "2026-12-24");
  const auto refused = [&](const std::string& user, const std::string& vehicle, const std::string& top) {
    try {
      parse_instance(day(user, vehicle, top));
    } catch (const InputError& e) {
      return e.path();
    }
    return std::string("accepted");
  };
  EXPECT_EQ(refused(R"("extra": {"phone": 27})", "", ""), "users[0].extra.phone");
  EXPECT_EQ(refused(R"("extra": ["phone"])", "", ""), "users[0].extra");
  EXPECT_EQ(refused(R"("extra": {"": "x"})", "", ""), "users[0].extra");
  EXPECT_EQ(refused("", R"(, "driver": 1)", ""), "vehicles[0].driver");
  EXPECT_EQ(refused("", R"(, "extra": {"plate": null})", ""), "vehicles[0].extra.plate");
  EXPECT_EQ(refused("", "", R"(, "date": "2026-12-32")"), "date");
  EXPECT_EQ(refused("", "", R"(, "date": "2026/12/24")"), "date");
}

}  // namespace
}  // namespace nctd::io
