// The dispatcher's outputs (issue 14 part 2): the plan view they are written from, the HTML page, GeoJSON and the
// CSV schedule. Hand-computed on SPEC §3's worked example; the page's rendering in a browser is
// tests/apps/test_cli.cpp, Cli.TheReportPageLoadsInChromium...
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/clock.h"
#include "core/errors.h"
#include "core/evaluator.h"
#include "io/build_instance.h"
#include "io/csv.h"
#include "io/travel_providers.h"
#include "report/driver_sheet.h"
#include "report/exports.h"
#include "report/html.h"
#include "report/plan_view.h"
#include "support/test_support.h"

namespace nctd::report {
namespace {

// SPEC §3: v1 a -> b, v2 c -> d, v3 unused.
Solution worked_plan() {
  Solution sol;
  sol.routes = {{0, {1, 2}}, {1, {3, 4}}};
  sol.method = "hand";
  return sol;
}

// docs/PROBLEM.md "Multi-trip": each trip of a vehicle is a route of its own on the page, labelled with its trip
// (a sheet per trip, the timeline and the map's legend), read from the evaluation; a one-trip day says nothing.
TEST(PlanView, SecondTripsAreLabelledByTrip) {
  InstanceSpec spec = testing::worked_example_spec();
  spec.vehicles.resize(1);
  spec.params.max_trips = 2;
  const Instance inst = io::build_instance(spec);
  Solution sol;
  sol.routes = {{0, {1, 2, 3}}, {0, {4}}};
  const PlanView v = plan_view(inst, evaluate(inst, sol));
  ASSERT_EQ(v.routes.size(), 2u);
  EXPECT_EQ(vehicle_label(v.routes[0]), "v1 trip 1");
  EXPECT_EQ(vehicle_label(v.routes[1]), "v1 trip 2");
  EXPECT_DOUBLE_EQ(v.routes[1].leaves, 503);  // 08:18 back + 5 min turnaround
  // Trip 1's deadline is trip 2's: d may be picked up by 08:44 at the latest (back 08:55), so trip 2 leaves by
  // 08:34 and trip 1 must be back by 08:29, not the day's 08:55.
  EXPECT_DOUBLE_EQ(v.routes[0].next_trip_latest, 514);
  EXPECT_DOUBLE_EQ(v.routes[0].due, 509);
  EXPECT_DOUBLE_EQ(v.routes[1].due, 535);
  EXPECT_EQ(v.routes[1].next_trip_latest, -1);
  const Instance plain = testing::worked_example();
  EXPECT_EQ(vehicle_label(plan_view(plain, evaluate(plain, worked_plan())).routes[0]), "v1");
}

TEST(PlanView, TheWorkedExampleHasItsHandComputedPickupsAndRides) {
  const Instance inst = testing::worked_example();
  const PlanView v = plan_view(inst, evaluate(inst, worked_plan()));
  ASSERT_EQ(v.routes.size(), 2u);
  EXPECT_EQ(v.routes[0].vehicle, "v1");
  EXPECT_EQ(v.routes[0].seats, "1W+2N");
  EXPECT_DOUBLE_EQ(v.routes[0].leaves, 474 - 5);  // a at 07:54, 5 min from the facility
  EXPECT_DOUBLE_EQ(v.routes[0].returns, 491);     // 08:11
  EXPECT_DOUBLE_EQ(v.routes[0].due, 535);         // 09:00 - beta 5
  EXPECT_NEAR(v.routes[0].ot, 15.8, 1e-9);
  EXPECT_NEAR(v.routes[1].ot, 20.0, 1e-9);
  ASSERT_EQ(v.stops.size(), 4u);
  // Ride = the route's return - the pickup: a 08:11 - 07:54, b 08:11 - 08:00, c 08:41 - 08:15, d 08:41 - 08:30.
  const double pickups[] = {474, 480, 495, 510}, rides[] = {17, 11, 26, 11};
  const char* users[] = {"a", "b", "c", "d"};
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(v.stops[i].user, users[i]);
    EXPECT_DOUBLE_EQ(v.stops[i].pickup, pickups[i]) << users[i];
    EXPECT_DOUBLE_EQ(v.stops[i].ride, rides[i]) << users[i];
  }
  EXPECT_EQ(v.stops[1].order, 2);
  EXPECT_TRUE(v.stops[1].wheelchair);
  EXPECT_DOUBLE_EQ(v.stops[0].window_open, 470);  // 08:00 - alpha 10
  EXPECT_DOUBLE_EQ(v.stops[0].window_close, 490);
  EXPECT_EQ(v.unused_vehicles, std::vector<std::string>{"v3"});
  EXPECT_TRUE(v.unassigned.empty());
}

TEST(PlanView, UsersInNoRouteAreListedAsUnassigned) {
  const Instance inst = testing::worked_example();
  Solution sol;
  sol.routes = {{0, {1, 2}}};
  const PlanView v = plan_view(inst, evaluate(inst, sol));
  EXPECT_EQ(v.unassigned, (std::vector<int>{3, 4}));
  EXPECT_EQ(v.unused_vehicles, (std::vector<std::string>{"v2", "v3"}));
}

// A lat/lng day with names and notes that need escaping.
Instance named_day() {
  InstanceSpec s = testing::worked_example_spec();
  s.travel_minutes.reset();
  s.coords = CoordKind::LatLng;
  s.facility = Point{36.3895, 139.0634};
  const double where[4][2] = {{36.40, 139.05}, {36.38, 139.07}, {36.39, 139.08}, {36.41, 139.06}};
  for (size_t i = 0; i < 4; ++i) s.users[i].location = Point{where[i][0], where[i][1]};
  s.users[0].name = "Tanaka <Hanako>";
  s.users[0].notes = "rings twice, \"back door\"";
  s.users[2].notes = "cane, needs a hand";
  for (auto& u : s.users) u.pickup = *u.pickup + 30;  // geodesic legs are longer than the matrix's
  for (auto& u : s.users) u.arrive_by = 600;
  return io::build_instance(s);
}

TEST(HtmlReport, HoldsEveryUserEscapedAMapATimelineAndASheetPerDriver) {
  const Instance inst = named_day();
  const Solution sol = worked_plan();
  const Evaluation ev = evaluate(inst, sol);
  const std::string page = html_report(inst, sol, ev);
  EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u);
  for (const char* id : {"a", "b", "c", "d"})
    EXPECT_NE(page.find(std::string("class=\"user\" data-user=\"") + id + "\""), std::string::npos) << id;
  EXPECT_NE(page.find("Tanaka &lt;Hanako&gt; (a)"), std::string::npos);
  EXPECT_EQ(page.find("<Hanako>"), std::string::npos);  // never raw
  EXPECT_NE(page.find("rings twice, &quot;back door&quot;"), std::string::npos);
  EXPECT_NE(page.find("<svg id=\"map\""), std::string::npos);
  EXPECT_NE(page.find("<svg id=\"timeline\""), std::string::npos);
  EXPECT_EQ(std::count(page.begin(), page.end(), '\n') > 20, true);
  // One sheet per used vehicle, the wheelchair user drawn as a square, the routes as polylines.
  size_t sheets = 0;
  for (size_t at = page.find("class=\"sheet\""); at != std::string::npos; at = page.find("class=\"sheet\"", at + 1))
    ++sheets;
  EXPECT_EQ(sheets, 2u);
  EXPECT_NE(page.find("class=\"stop wheelchair\" data-user=\"b\""), std::string::npos);
  EXPECT_NE(page.find("<polyline class=\"route\" data-route=\"1\""), std::string::npos);
  EXPECT_NE(page.find("Unused vehicles: v3"), std::string::npos);
  // Offline: nothing is fetched from anywhere.
  EXPECT_EQ(page.find("http"), std::string::npos);
  EXPECT_EQ(page.find(" src="), std::string::npos);
}

TEST(HtmlReport, ADayWithoutCoordinatesHasNoMapButEverythingElse) {
  const Instance inst = testing::worked_example();
  const std::string page = html_report(inst, worked_plan(), evaluate(inst, worked_plan()));
  EXPECT_EQ(page.find("<svg id=\"map\""), std::string::npos);
  EXPECT_NE(page.find("No map"), std::string::npos);
  EXPECT_NE(page.find("<svg id=\"timeline\""), std::string::npos);
}

TEST(HtmlReport, AnInfeasiblePlanShowsItsViolationsAndUnassignedUsers) {
  const Instance inst = testing::worked_example();
  Solution sol;
  sol.routes = {{1, {2}}};  // b (wheelchair) on v2, which has no wheelchair seat; a, c, d unserved
  const std::string page = html_report(inst, sol, evaluate(inst, sol));
  EXPECT_NE(page.find("INFEASIBLE"), std::string::npos);
  EXPECT_NE(page.find("class=\"violations\""), std::string::npos);
  EXPECT_NE(page.find("<b>capacity_wheelchair</b>"), std::string::npos) << page;
  for (const char* id : {"a", "c", "d"})
    EXPECT_NE(page.find(std::string("<li class=\"user\" data-user=\"") + id + "\""), std::string::npos) << id;
  EXPECT_NE(page.find("1 of 4"), std::string::npos);  // users served
}

// Issue 34: a replan's call list (who, what changed, vehicle and time before and after) is on the page with a box
// to tick per call; the user's name and phone come from the day; a page without one has no such section.
TEST(HtmlReport, AReplansCallListIsOnThePageWithABoxPerCall) {
  const Instance inst = named_day();
  const Solution sol = worked_plan();
  const Evaluation ev = evaluate(inst, sol);
  ReportNotes notes;
  notes.calls = {{"c", "moved", "v2", "v1", 495, 500}, {"d", "added", "", "v2", -1, 510}};
  const std::string page = html_report(inst, sol, ev, notes);
  EXPECT_NE(page.find("<h2>Calls to make</h2>"), std::string::npos);
  EXPECT_NE(page.find("<td>moved</td><td>v2 08:15</td><td>v1 08:20</td><td><span class=\"box\"></span></td>"),
            std::string::npos)
      << page.substr(page.find("Calls to make"), 600);
  EXPECT_NE(page.find("<td>added</td><td>-</td><td>v2 08:30</td>"), std::string::npos);
  EXPECT_EQ(html_report(inst, sol, ev).find("Calls to make"), std::string::npos);
}

// Issue 34: a plan that leaves users out but keeps every rule is PARTIAL, not a red INFEASIBLE; each user left
// out shows the reason and hints given, the set-level hint once, and a marker on the map; plain KPIs.
TEST(HtmlReport, APartialPlanIsShownAsPartialWithReasonsHintsAndMapMarkers) {
  const Instance inst = named_day();
  Solution sol;
  sol.routes = {{0, {1}}};  // a only; b, c, d left out
  const Evaluation ev = evaluate(inst, sol);
  ASSERT_FALSE(ev.feasible);
  ReportNotes notes;
  notes.left_out = {{"c", "every vehicle is in use", {"one more vehicle like v1 for c"}}};
  notes.set_hint = "one more vehicle like v1 serves all 3 users left out: b, c, d";
  const std::string page = html_report(inst, sol, ev, notes);
  EXPECT_NE(page.find("PARTIAL"), std::string::npos);
  EXPECT_EQ(page.find("INFEASIBLE"), std::string::npos);
  EXPECT_NE(page.find("why: every vehicle is in use"), std::string::npos);
  EXPECT_NE(page.find("<li>one more vehicle like v1 for c</li>"), std::string::npos);
  EXPECT_NE(page.find("One change for them all:</b> one more vehicle like v1 serves all 3"), std::string::npos);
  for (const char* id : {"b", "c", "d"})
    EXPECT_NE(page.find(std::string("class=\"stop unassigned\" data-user=\"") + id + "\""), std::string::npos) << id;
  // Plain KPIs and OT explained once.
  EXPECT_NE(page.find("minutes driven"), std::string::npos);
  EXPECT_NE(page.find("kilometres"), std::string::npos);
  EXPECT_NE(page.find("on time (picked up within the window)</th><td>1 of 1"), std::string::npos);
  EXPECT_NE(page.find("OT (operating time) is the research score"), std::string::npos);
  // The return deadline says where it comes from: the earliest arrival due on board, less beta.
  EXPECT_NE(page.find("less 5 min to get everyone in"), std::string::npos);
}

TEST(HtmlReport, KilometresAreTheStraightLinesBetweenStops) {
  const Instance inst = named_day();
  Solution sol;
  sol.routes = {{0, {1}}};
  const std::string page = html_report(inst, sol, evaluate(inst, sol));
  const double km = 2 * io::point_distance_km(inst.coords(), *inst.spec().facility, *inst.user(1).location);
  EXPECT_NE(page.find(fmt::format("{:.1f} km in all", km)), std::string::npos) << km;
}

TEST(GeoJson, RoutesAreLineStringsAndStopsArePointsInLngLatOrder) {
  const Instance inst = named_day();
  const nlohmann::json g = nlohmann::json::parse(geojson_export(inst, evaluate(inst, worked_plan())));
  EXPECT_EQ(g["type"], "FeatureCollection");
  const auto& f = g["features"];
  ASSERT_EQ(f.size(), 1u + 2u + 4u);  // facility, 2 routes, 4 stops
  EXPECT_EQ(f[0]["properties"]["kind"], "facility");
  EXPECT_EQ(f[0]["geometry"]["coordinates"], nlohmann::json::array({139.0634, 36.3895}));
  const auto& route = f[1];
  EXPECT_EQ(route["geometry"]["type"], "LineString");
  EXPECT_EQ(route["properties"]["vehicle"], "v1");
  // facility -> a -> b -> facility
  EXPECT_EQ(route["geometry"]["coordinates"],
            nlohmann::json::parse("[[139.0634,36.3895],[139.05,36.4],[139.07,36.38],[139.0634,36.3895]]"));
  const auto& a = f[3];
  EXPECT_EQ(a["geometry"]["type"], "Point");
  EXPECT_EQ(a["properties"]["user"], "a");
  EXPECT_EQ(a["properties"]["name"], "Tanaka <Hanako>");  // JSON needs no HTML escaping
  EXPECT_EQ(a["properties"]["order"], 1);
  EXPECT_EQ(f[4]["properties"]["wheelchair"], true);
}

TEST(GeoJson, ADayWithoutLatLngIsRefusedNamingTheFormat) {
  const Instance inst = testing::worked_example();
  try {
    geojson_export(inst, evaluate(inst, worked_plan()));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--format"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("lat/lng"), std::string::npos) << e.what();
  }
}

TEST(ScheduleCsv, OneRowPerStopQuotedWhereNeededAndReadableBack) {
  const Instance inst = named_day();
  Solution sol;
  sol.routes = {{0, {1, 2}}};  // c and d unassigned
  const Evaluation ev = evaluate(inst, sol);
  const std::vector<io::CsvRow> rows = io::parse_csv(schedule_csv(inst, ev), "schedule.csv");
  ASSERT_EQ(rows.size(), 1u + 4u);
  ASSERT_EQ(rows[0].fields.size(), 14u);
  EXPECT_EQ(rows[0].fields[0], "vehicle");
  EXPECT_EQ(rows[1].fields[0], "v1");
  EXPECT_EQ(rows[1].fields[2], "a");
  EXPECT_EQ(rows[1].fields[3], "Tanaka <Hanako>");
  EXPECT_EQ(rows[1].fields[13], "rings twice, \"back door\"");  // the comma and quotes survive
  EXPECT_EQ(rows[2].fields[9], "yes");                          // b: wheelchair
  const double ride = ev.routes[0].schedule.return_time - ev.routes[0].schedule.pickups[0];
  EXPECT_NEAR(std::stod(rows[1].fields[11]), ride, 0.005);
  for (const size_t r : {3u, 4u}) {
    ASSERT_EQ(rows[r].fields.size(), 14u);
    EXPECT_EQ(rows[r].fields[0], "");  // no vehicle
    EXPECT_EQ(rows[r].fields[4], "");  // no pickup
  }
  EXPECT_EQ(rows[3].fields[13], "cane, needs a hand");
}

// Issue 34: the day's extra texts (a roster's address, phone, ...) and the vehicles' drivers reach the CSV
// schedule and the driver sheets; a day without them keeps the columns above.
Instance day_with_extras() {
  InstanceSpec s = named_day().spec();
  s.users[0].extra = {{"address", "前橋市大手町1-1"}, {"phone", "027-000-0001"}};
  s.users[2].extra = {{"phone", "=1+1"}, {"order", "third"}};  // a formula is neutralised; order is a column
  s.vehicles[0].driver = "田中 <次郎>";
  s.vehicles[0].extra = {{"plate", "群馬 500"}};
  s.date = "2026-12-24";
  return io::build_instance(s);
}

TEST(ScheduleCsv, ExtraTextsAndTheDriverFollowTheNotes) {
  const Instance inst = day_with_extras();
  Solution sol;
  sol.routes = {{0, {1, 2}}};  // c and d unassigned
  const std::vector<io::CsvRow> rows = io::parse_csv(schedule_csv(inst, evaluate(inst, sol)), "schedule.csv");
  ASSERT_EQ(rows.size(), 5u);
  const std::vector<std::string> more = {"driver", "address", "extra.order", "phone"};
  ASSERT_EQ(rows[0].fields.size(), 14u + more.size());
  for (size_t c = 0; c < more.size(); ++c) EXPECT_EQ(rows[0].fields[14 + c], more[c]);
  EXPECT_EQ(rows[1].fields[2], "a");
  EXPECT_EQ(rows[1].fields[14], "田中 <次郎>");
  EXPECT_EQ(rows[1].fields[15], "前橋市大手町1-1");
  EXPECT_EQ(rows[1].fields[17], "027-000-0001");
  EXPECT_EQ(rows[2].fields[15], "");  // b has none
  EXPECT_EQ(rows[3].fields[2], "c");  // unassigned: no driver
  EXPECT_EQ(rows[3].fields[14], "");
  EXPECT_EQ(rows[3].fields[16], "third");
  EXPECT_EQ(rows[3].fields[17], "'=1+1");
  for (const io::CsvRow& row : rows) EXPECT_EQ(row.fields.size(), 18u);
}

TEST(HtmlReport, TheDriverSheetShowsTheDriverAndEachUsersExtraTexts) {
  const Instance inst = day_with_extras();
  const Solution sol = worked_plan();
  const std::string page = html_report(inst, sol, evaluate(inst, sol));
  EXPECT_NE(
      page.find("Driver sheet: v1</h2>\n<p class=\"sheet-facts\">date: <b>2026-12-24 (Thu)</b> · vehicle: "
                "<b>v1</b> (1W+2N seats) · driver: <b class=\"driver\">田中 &lt;次郎&gt;</b> · plate: 群馬 500</p>"),
      std::string::npos)
      << page;
  // Address and phone first (each in its own line), then the other columns by name: "order" sorts before "phone".
  EXPECT_NE(
      page.find("<td class=\"who\"><b>Tanaka &lt;Hanako&gt;</b><div class=\"small\">a</div></td><td "
                "class=\"contact\"><div class=\"extra "
                "address\">address: 前橋市大手町1-1</div><div class=\"extra phone\">phone: 027-000-0001</div></td>"),
      std::string::npos);
  EXPECT_NE(page.find("<div class=\"extra phone\">phone: =1+1</div><div class=\"extra\">order: third</div>"),
            std::string::npos);
  EXPECT_NE(page.find("<th>address · phone</th>"), std::string::npos);
  EXPECT_NE(page.find("<title>Transport plan: worked-example (2026-12-24)</title>"), std::string::npos);
  EXPECT_EQ(page.find("<次郎>"), std::string::npos);
  // Without extras the sheet has no contact column, no driver, and the day's name stands for the date.
  const Instance plain = named_day();
  const std::string before = html_report(plain, sol, evaluate(plain, sol));
  EXPECT_EQ(before.find("class=\"extra"), std::string::npos);
  EXPECT_EQ(before.find("<th>address · phone</th>"), std::string::npos);
  EXPECT_EQ(before.find("driver:"), std::string::npos);
  EXPECT_NE(before.find("<p class=\"sheet-facts\">day: <b>worked-example</b> · vehicle: <b>v1</b>"), std::string::npos);
}

TEST(DriverSheet, AddressAndPhoneColumnsComeFirstWhateverTheRosterCallsThem) {
  const std::map<std::string, std::string> extra = {{"zeta", "z"},   {"phone", "p"}, {"住所", "j"}, {"Address", "A"},
                                                    {"mobile", "m"}, {"電話", "t"},  {"floor", "3"}};
  std::vector<std::string> order;
  for (const auto& [key, value] : extras_for_driver(extra)) order.push_back(key);
  EXPECT_EQ(order, (std::vector<std::string>{"Address", "住所", "mobile", "phone", "電話", "floor", "zeta"}));
}

// Issue 34: the sheet said "ready by" the window's opening (08:43 for a 09:02 pickup). Be ready at is the promised
// pickup less the margin, never before the window opens.
TEST(DriverSheet, BeReadyAtIsThePromisedPickupLessTheMarginNeverBeforeTheWindow) {
  StopRow stop;
  stop.window_open = 8 * 60 + 43, stop.window_close = 9 * 60 + 23, stop.pickup = 9 * 60 + 2;
  EXPECT_DOUBLE_EQ(be_ready_at(stop, 5), 8 * 60 + 57);
  EXPECT_DOUBLE_EQ(be_ready_at(stop, 0), stop.pickup);
  EXPECT_DOUBLE_EQ(be_ready_at(stop, 30), stop.window_open);  // not before the window
  stop.pickup = 8 * 60 + 45;
  EXPECT_DOUBLE_EQ(be_ready_at(stop, 5), 8 * 60 + 43);
  stop.pickup = 8 * 60 + 40;  // an infeasible plan's pickup before the window: ready by the pickup itself
  EXPECT_DOUBLE_EQ(be_ready_at(stop, 5), stop.pickup);
}

// The worked example with c's window widened: its pickup then lies well after the window opens, the case that
// the old "ready by" got wrong.
Instance day_with_a_wide_window() {
  InstanceSpec s = day_with_extras().spec();
  s.users[2].window = std::make_pair(*s.users[2].pickup - 40, *s.users[2].pickup + 10);
  return io::build_instance(s);
}

std::string between(const std::string& page, const std::string& from, const std::string& to, size_t start = 0) {
  const size_t a = page.find(from, start);
  if (a == std::string::npos) return "";
  const size_t b = page.find(to, a);
  return page.substr(a, b == std::string::npos ? std::string::npos : b - a);
}

// The text after `prefix` up to the next tag.
std::string text_after(const std::string& s, const std::string& prefix) {
  const size_t a = s.find(prefix);
  if (a == std::string::npos) return "(no " + prefix + ")";
  const size_t from = a + prefix.size();
  return s.substr(from, s.find('<', from) - from);
}

TEST(DriverSheet, EachStopShowsRequestedPromisedAndReadyTimesAndTwoBoxesToTick) {
  const Instance inst = day_with_a_wide_window();
  const Solution sol = worked_plan();
  const Evaluation ev = evaluate(inst, sol);
  const PlanView v = plan_view(inst, ev);
  const std::string page = html_report(inst, sol, ev);
  ASSERT_EQ(v.stops.size(), 4u);
  bool a_pickup_well_inside_its_window = false;
  for (const StopRow& st : v.stops) {
    const std::string row =
        between(page, "<tr class=\"user\" data-user=\"" + st.user + "\"><td class=\"order\">", "</tr>");
    ASSERT_FALSE(row.empty()) << st.user;
    EXPECT_NE(row.find("<td class=\"requested\">" + format_clock(st.requested) + "</td>"), std::string::npos) << row;
    EXPECT_NE(row.find("<td class=\"promised\"><b>" + format_clock(st.pickup) + "</b>"), std::string::npos) << row;
    const std::string ready = text_after(row, "<td class=\"ready\"><b>");
    EXPECT_EQ(ready, format_clock(std::max(st.pickup - 5, st.window_open))) << row;
    if (st.pickup > st.window_open + 5) {
      a_pickup_well_inside_its_window = true;
      EXPECT_NE(ready, format_clock(st.window_open)) << "be ready at must not be the window's opening: " << row;
    }
    EXPECT_NE(row.find("<span class=\"box\" title=\"picked up\"></span>"), std::string::npos) << row;
    EXPECT_NE(row.find("<span class=\"box\" title=\"absent\"></span>"), std::string::npos) << row;
  }
  EXPECT_TRUE(a_pickup_well_inside_its_window) << "the day no longer tests the old bug";
  EXPECT_EQ(page.find("ready by"), std::string::npos);
  // A margin of 0: the promised time itself.
  SheetOptions exact;
  exact.ready_margin = 0;
  const std::string at_the_minute = html_report(inst, sol, ev, {}, exact);
  for (const StopRow& st : v.stops)
    EXPECT_NE(at_the_minute.find("<td class=\"ready\"><b>" + format_clock(st.pickup) + "</b>"), std::string::npos);
  // The facility arrival closes each table, the deadline is explained above it.
  EXPECT_NE(page.find("<tr class=\"arrival\"><td></td><td colspan=\"4\">arrive at the facility</td><td><b>" +
                      format_clock(v.routes[0].returns) + "</b>"),
            std::string::npos);
  EXPECT_NE(page.find("less 5 min to get everyone in"), std::string::npos);
}

// A user given a window and no time asked for none: the sheet does not make one up (the window's middle).
TEST(DriverSheet, AUserGivenOnlyAWindowHasNoRequestedTime) {
  InstanceSpec s = day_with_extras().spec();
  s.users[0].window = std::make_pair(*s.users[0].pickup - 10, *s.users[0].pickup + 10);
  s.users[0].pickup.reset();
  const Instance inst = io::build_instance(s);
  const std::string page = html_report(inst, worked_plan(), evaluate(inst, worked_plan()));
  const std::string row = between(page, "<tr class=\"user\" data-user=\"a\">", "</tr>");
  EXPECT_NE(row.find("<td class=\"requested\"><small>window only</small></td>"), std::string::npos) << row;
  EXPECT_NE(page.find("<tr class=\"user\" data-user=\"b\">"), std::string::npos);
  EXPECT_EQ(between(page, "<tr class=\"user\" data-user=\"b\">", "</tr>").find("window only"), std::string::npos);
}

TEST(DriverSheet, EachSheetHasAMapOfItsOwnRouteNumberedInOrderInTheRoutesColour) {
  const Instance inst = day_with_extras();
  const Solution sol = worked_plan();  // v1: a, b; v2: c, d
  const std::string page = html_report(inst, sol, evaluate(inst, sol));
  const char* const users[2][2] = {{"a", "b"}, {"c", "d"}};
  for (int r = 0; r < 2; ++r) {
    const std::string sheet =
        between(page, fmt::format("<section class=\"sheet\" data-route=\"{}\">", r), "</section>");
    const std::string map = between(sheet, fmt::format("<svg class=\"route-map\" data-route=\"{}\"", r), "</svg>");
    ASSERT_FALSE(map.empty()) << sheet;
    EXPECT_NE(map.find("stroke=\"" + route_colour(r) + "\""), std::string::npos) << map;
    EXPECT_NE(map.find("class=\"facility\""), std::string::npos);
    for (int k = 0; k < 2; ++k) {  // its own users, numbered 1 and 2; nobody else's
      const std::string marker = between(map, std::string("data-user=\"") + users[r][k] + "\"", "</g>");
      EXPECT_NE(marker.find(fmt::format(">{}</text>", k + 1)), std::string::npos) << marker;
      EXPECT_EQ(map.find(std::string("data-user=\"") + users[1 - r][k] + "\""), std::string::npos) << map;
    }
  }
  EXPECT_NE(page.find("class=\"stop wheelchair\" data-user=\"b\"><rect"), std::string::npos);  // b is square
  // A day without coordinates has no map, on the sheets either.
  const Instance matrix = testing::worked_example();
  EXPECT_EQ(html_report(matrix, sol, evaluate(matrix, sol)).find("<svg class=\"route-map\""), std::string::npos);
}

TEST(DriverSheet, ADropoffDaysSheetAsksNobodyToBeReadyAndHasOneBoxPerStop) {
  const Instance inst = io::build_instance(testing::dropoff_example_spec());
  Solution sol;
  sol.routes = {{0, {3, 1, 2}}};
  const Evaluation ev = evaluate(inst, sol);
  const std::string page = html_report(inst, sol, ev);
  EXPECT_EQ(page.find("be ready at"), std::string::npos);
  EXPECT_NE(page.find("<th>home at <small>(window, ride)</small></th>"), std::string::npos);
  size_t boxes = 0;
  for (size_t at = page.find("title=\"home\""); at != std::string::npos; at = page.find("title=\"home\"", at + 1))
    ++boxes;
  EXPECT_EQ(boxes, 3u);
  EXPECT_EQ(page.find("title=\"absent\""), std::string::npos);
}

// Print: A4, one vehicle per page, the map and the timeline kept (issue 34: print used to hide them), and a font
// stack that finds a Japanese font on Linux, macOS and Windows. What a browser makes of it: Cli.TheReportPrints...
TEST(HtmlReport, PrintsOnA4KeepingTheMapAndTimelineWithACjkFontStack) {
  const Instance inst = day_with_extras();
  const std::string page = html_report(inst, worked_plan(), evaluate(inst, worked_plan()));
  EXPECT_NE(page.find("@page{size:A4"), std::string::npos);
  EXPECT_NE(page.find(".sheet{break-before:page"), std::string::npos);
  const std::string overview = between(page, "<section class=\"overview\">", "</section>");
  EXPECT_NE(overview.find("<svg id=\"map\""), std::string::npos);
  EXPECT_NE(overview.find("<svg id=\"timeline\""), std::string::npos);
  // Print hides only the hint to click the legend.
  size_t hidden = 0;
  for (size_t at = page.find("display:none"); at != std::string::npos; at = page.find("display:none", at + 1)) ++hidden;
  EXPECT_EQ(hidden, 1u);
  EXPECT_NE(page.find(".screen-only{display:none}"), std::string::npos);
  const std::string fonts = between(page, "body{font-family:", ";");
  for (const char* family :
       {"\"Noto Sans CJK JP\"", "\"IPAGothic\"", "\"Hiragino Sans\"", "\"Yu Gothic\"", "\"Meiryo\""})
    EXPECT_NE(fonts.find(family), std::string::npos) << family << " in " << fonts;
  ASSERT_GE(fonts.size(), 10u);
  EXPECT_EQ(fonts.substr(fonts.size() - 10), "sans-serif");
}

TEST(Csv, FieldsAreQuotedOnlyWhenTheyMustBe) {
  EXPECT_EQ(io::csv_field("plain"), "plain");
  EXPECT_EQ(io::csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(io::csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(io::csv_field("two\nlines"), "\"two\nlines\"");
}

}  // namespace
}  // namespace nctd::report
