// engine::replan (issue 14, nctd replan): what is under way stays exactly as
// it was, cancelled users leave, added ones are served, nobody is reached
// before a vehicle leaving now could, and the listed changes are the
// differences between the two plans.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "core/errors.h"
#include "core/evaluator.h"
#include "core/tolerance.h"
#include "engine/replan.h"
#include "io/build_instance.h"
#include "io/instance_json.h"
#include "support/test_support.h"

namespace nctd {
namespace {

struct Stop {
  std::string vehicle;
  double time;
  int order;
};

std::map<std::string, Stop> stops(const Instance& day, const Evaluation& ev) {
  std::map<std::string, Stop> out;
  for (const RouteResult& r : ev.routes)
    for (size_t p = 0; p < r.users.size(); ++p)
      out[day.user_id(r.users[p])] = {day.vehicle_id(r.vehicle), r.schedule.pickups[p], static_cast<int>(p)};
  return out;
}

UserSpec new_user(const std::string& id, double x, double y, double pickup) {
  UserSpec u;
  u.id = id;
  u.location = Point{x, y};
  u.pickup = pickup;
  u.arrive_by = pickup + 60;
  u.task = 2;
  return u;
}

engine::SolveRequest quick() {
  engine::SolveRequest r;
  r.options.set("max-iterations", int64_t{400});
  return r;
}

// A random planar day, solved, re-planned at a minute when some routes are under way.
struct Morning {
  Instance day;
  Solution plan;
  Evaluation ev;
};
std::optional<Morning> morning(uint64_t seed) {
  testing::RandomInstanceOptions opt;
  opt.users = 12;
  opt.vehicles = 5;
  opt.horizon = 120;
  Instance day = io::build_instance(testing::random_instance_spec(seed, opt));
  const engine::SolveReport rep = engine::solve(day, quick());
  if (!rep.solution) return std::nullopt;
  return Morning{day, *rep.solution, *rep.evaluation};
}

TEST(ReplanProperty, KeptStopsAreUnchangedAndTheChangesAreTheDifferences) {
  int tested = 0, with_under_way = 0;
  for (uint64_t seed = 1; seed <= 40 && tested < 12; ++seed) {
    const auto m = morning(seed);
    if (!m) continue;
    // Now: just after the second departure, so some routes are under way and some are not.
    std::vector<double> departs;
    for (const RouteResult& r : m->ev.routes)
      if (!r.users.empty()) departs.push_back(r.schedule.depart);
    std::sort(departs.begin(), departs.end());
    if (departs.size() < 3) continue;
    const double now = departs[1] + 0.5;
    // Cancel one user on a route not yet under way, add one whose window is well after now.
    std::string cancel;
    for (const RouteResult& r : m->ev.routes)
      if (!r.users.empty() && r.schedule.depart > now && cancel.empty()) cancel = m->day.user_id(r.users.back());
    engine::ReplanRequest req;
    req.now = now;
    req.cancel = {cancel};
    req.add = {new_user("new1", 4, 4, std::max(now + 45, 540.0))};
    req.solve = quick();
    engine::ReplanResult res;
    try {
      res = engine::replan(m->day, m->plan, req);
    } catch (const InputError&) {
      continue;  // e.g. a user no vehicle can still reach in its window: tested below
    }
    ++tested;
    const Instance& day2 = *res.day;
    ASSERT_TRUE(res.evaluation.feasible) << "seed " << seed;
    EXPECT_TRUE(evaluate(day2, res.plan).feasible);   // the plan as written holds on the new day
    EXPECT_EQ(day2.num_users(), m->day.num_users());  // one out, one in
    EXPECT_FALSE(day2.find_user(cancel));
    const auto before = stops(m->day, m->ev), after = stops(day2, res.evaluation);
    ASSERT_TRUE(after.count("new1"));
    int under_way = 0;
    for (const RouteResult& r : m->ev.routes) {
      if (r.users.empty() || r.schedule.depart > now) continue;
      ++under_way;
      for (int u : r.users) {  // every stop of a route under way: same vehicle, same minute, same order
        const Stop& was = before.at(m->day.user_id(u));
        const Stop& is = after.at(m->day.user_id(u));
        EXPECT_EQ(is.vehicle, was.vehicle);
        EXPECT_NEAR(is.time, was.time, kTimeEps);
        EXPECT_EQ(is.order, was.order);
      }
    }
    with_under_way += under_way > 0;
    EXPECT_EQ(res.routes_under_way, under_way);
    // No user off the routes under way is reached before a vehicle leaving now could.
    for (const auto& [id, st] : after) {
      const int u = *day2.find_user(id);
      bool on_under_way = false;
      for (const RouteResult& r : m->ev.routes)
        for (int v : r.users) on_under_way = on_under_way || (m->day.user_id(v) == id && r.schedule.depart <= now);
      if (!on_under_way) {
        EXPECT_GE(st.time, now + day2.travel(0, u) - kTimeEps) << id;
      }
    }
    // The listed changes are exactly the differences.
    std::map<std::string, std::string> kind_of;
    for (const engine::PlanChange& c : res.changes) kind_of[c.user] = c.kind;
    for (const auto& [id, was] : before) {
      std::string expected;
      if (id == cancel)
        expected = "cancelled";
      else if (after.at(id).vehicle != was.vehicle)
        expected = "moved";
      else if (std::fabs(after.at(id).time - was.time) >= 0.5)
        expected = "retimed";
      EXPECT_EQ(kind_of.count(id) ? kind_of[id] : "", expected) << id;
    }
    EXPECT_EQ(kind_of["new1"], "added");
    // Locked in the plan: exactly the routes under way.
    int locked = 0;
    for (const Route& r : res.plan.routes) locked += r.locked;
    EXPECT_EQ(locked, under_way);
  }
  EXPECT_GE(tested, 6);
  EXPECT_GE(with_under_way, 6);
}

TEST(Replan, NothingChangedKeepsThePlan) {
  const auto m = morning(3);
  ASSERT_TRUE(m);
  engine::ReplanRequest req;
  req.now = m->day.day_start() - 60;  // before anyone left
  req.solve = quick();
  req.min_gain = 1;  // never re-optimise
  const engine::ReplanResult res = engine::replan(m->day, m->plan, req);
  EXPECT_TRUE(res.changes.empty());
  EXPECT_EQ(res.users_kept, m->day.num_users());
  EXPECT_FALSE(res.reoptimised);
  EXPECT_NEAR(res.evaluation.objective, m->ev.objective, 1e-9);
}

TEST(Replan, TheMilpReoptimisesADayWithNothingUnderWayAndKeepsTheRoutesOtherwise) {
  const auto m = morning(3);
  ASSERT_TRUE(m);
  engine::ReplanRequest req;
  req.solve.method = "milp";
  req.solve.options.set("time-limit", 1.0);
  req.min_gain = 0;
  req.now = m->day.day_start() - 60;  // nothing under way: the MILP plans the whole day
  engine::ReplanResult res = engine::replan(m->day, m->plan, req);
  EXPECT_TRUE(res.evaluation.feasible);
  EXPECT_TRUE(res.reoptimised_objective.has_value());
  double depart = 1e9;
  for (const RouteResult& r : m->ev.routes)
    if (!r.users.empty()) depart = std::min(depart, r.schedule.depart);
  req.now = depart + 0.5;  // one route under way: the MILP cannot plan around it, the routes are kept
  res = engine::replan(m->day, m->plan, req);
  EXPECT_TRUE(res.evaluation.feasible);
  EXPECT_FALSE(res.reoptimised);
  EXPECT_TRUE(res.changes.empty());
  bool noted = false;
  for (const std::string& n : res.notes) noted = noted || n.find("cannot plan around") != std::string::npos;
  EXPECT_TRUE(noted);
}

TEST(Replan, ADropoffPassengerOnBoardCannotBeCancelled) {
  InstanceSpec s;
  s.name = "dropoff-replan";
  s.direction = Direction::Dropoff;
  for (const auto& [id, ts, dep] : {std::tuple{"a", 850.0, 830.0}, std::tuple{"b", 880.0, 835.0}}) {
    UserSpec u;
    u.id = id;
    u.pickup = ts;
    u.task = 2;
    u.depart_after = dep;
    s.users.push_back(u);
  }
  s.vehicles = {{"v1", 0, 3}};
  s.travel_minutes = std::vector<std::vector<double>>{{0, 5, 8}, {5, 0, 4}, {8, 4, 0}};
  const Instance day = io::build_instance(s);
  Solution plan;
  plan.routes = {Route(0, {1, 2})};
  const Evaluation ev = evaluate(day, plan);
  ASSERT_TRUE(ev.feasible);
  engine::ReplanRequest req;
  req.solve = quick();
  req.now = ev.routes[0].schedule.depart + 1;  // left, nobody home yet
  req.cancel = {"b"};
  try {
    engine::replan(day, plan, req);
    FAIL() << "cancelled a passenger on board";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("on board v1"), std::string::npos) << e.what();
  }
  req.now = ev.routes[0].schedule.depart - 1;  // not left yet: fine
  EXPECT_EQ(engine::replan(day, plan, req).day->num_users(), 1);
}

TEST(Replan, BadRequestsNameTheirOption) {
  const auto m = morning(3);
  ASSERT_TRUE(m);
  double first_pickup = 1e9, depart = 0;
  std::string first_user;
  for (const RouteResult& r : m->ev.routes)
    if (!r.users.empty() && r.schedule.pickups[0] < first_pickup) {
      first_pickup = r.schedule.pickups[0];
      depart = r.schedule.depart;
      first_user = m->day.user_id(r.users[0]);
    }
  auto message = [&](engine::ReplanRequest req) {
    req.solve = quick();
    try {
      engine::replan(m->day, m->plan, req);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  engine::ReplanRequest picked_up;
  picked_up.now = first_pickup + 1;
  picked_up.cancel = {first_user};
  EXPECT_NE(message(picked_up).find("--cancel"), std::string::npos);
  EXPECT_NE(message(picked_up).find("was picked up"), std::string::npos);
  engine::ReplanRequest unknown;
  unknown.now = depart;
  unknown.cancel = {"nobody"};
  EXPECT_NE(message(unknown).find("unknown user id"), std::string::npos);
  engine::ReplanRequest twice;
  twice.now = depart;
  twice.add = {new_user(first_user, 1, 1, 600)};
  EXPECT_NE(message(twice).find("already in the day"), std::string::npos);
  engine::ReplanRequest late;  // a new user whose window closed before a vehicle leaving now gets there
  late.now = 700;
  late.add = {new_user("late", 1, 1, 690)};
  const std::string text = message(late);
  EXPECT_NE(text.find("--now"), std::string::npos) << text;
  EXPECT_NE(text.find("late"), std::string::npos) << text;
}

}  // namespace
}  // namespace nctd
