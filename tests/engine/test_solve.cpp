// The solve() seam: every method reachable through the registry with its
// options declared once, option values checked by name, weights changed
// without rebuilding the instance, stop limits and interrupts honoured, and
// every plan re-scored by the evaluator.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <set>
#include <thread>

#include "core/errors.h"
#include "core/evaluator.h"
#include "core/stop.h"
#include "engine/registry.h"
#include "engine/solve.h"
#include "io/build_instance.h"
#include "search/insertion.h"
#include "search/relaxation.h"
#include "support/test_support.h"

namespace nctd {
namespace {

using namespace nctd::engine;  // the engine layer: solve(), the registry, options

TEST(Registry, EveryMethodSolvesTheWorkedExampleWithItsDefaults) {
  const Instance inst = testing::worked_example();
  std::set<std::string> names;
  for (const MethodInfo& m : methods()) {
    names.insert(m.name);
    SolveRequest r;
    r.method = m.name;
    const SolveReport rep = solve(inst, r);
    ASSERT_TRUE(rep.solution) << m.name;
    EXPECT_TRUE(rep.evaluation->feasible) << m.name;
    EXPECT_EQ(rep.solution->method, m.name);
    EXPECT_TRUE(rep.status == Status::Feasible || rep.status == Status::Optimal) << m.name;
    EXPECT_EQ(rep.solution->status, rep.status);
    EXPECT_EQ(rep.time_limit_s, m.default_time_limit_s) << m.name;
  }
  EXPECT_EQ(names, (std::set<std::string>{"search", "hgs", "milp", "exact", "insertion", "nsga2", "moead"}));
}

// A request that names no method runs the default, hgs, except where only
// search can go (partial plans, deviation pricing), and then says why.
TEST(Registry, TheDefaultMethodIsHgsWhereItCanGo) {
  const Instance inst = testing::worked_example();
  SolveRequest r;
  std::string why = "stale";
  EXPECT_EQ(resolved_method(inst, r, &why), "hgs");
  EXPECT_EQ(why, "");
  r.options.set("time-limit", 0.2);
  const SolveReport plain = solve(inst, r);
  EXPECT_EQ(plain.method, "hgs");
  ASSERT_TRUE(plain.solution);
  EXPECT_EQ(plain.solution->method, "hgs");

  SolveRequest partial;
  partial.options.set("allow-unassigned", true);
  partial.options.set("time-limit", 0.2);
  EXPECT_EQ(resolved_method(inst, partial, &why), "search");
  EXPECT_NE(why.find("--allow-unassigned"), std::string::npos) << why;
  EXPECT_NO_THROW(validate_request(partial));  // the option is search's, and search is what runs
  const SolveReport rep = solve(inst, partial);
  EXPECT_EQ(rep.method, "search");
  ASSERT_FALSE(rep.notes.empty());
  EXPECT_EQ(rep.notes.front(), why);
  partial.options.set("threads", int64_t{2});  // hgs's, not search's: the error says why search ran
  try {
    solve(inst, partial);
    ADD_FAILURE() << "--threads with --allow-unassigned was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "--threads");
    EXPECT_NE(std::string(e.what()).find("--allow-unassigned"), std::string::npos) << e.what();
  }

  SolveRequest deviation;
  Weights w = Objective::weights_of(inst.params());
  w.deviation = 0.2;
  deviation.weights = w;
  deviation.options.set("time-limit", 0.2);
  EXPECT_EQ(resolved_method(inst, deviation, &why), "search");
  EXPECT_NE(why.find("deviation"), std::string::npos) << why;
  EXPECT_EQ(solve(inst, deviation).method, "search");

  SolveRequest named;  // a named method is never replaced
  named.method = "insertion";
  EXPECT_EQ(resolved_method(inst, named, &why), "insertion");
  EXPECT_EQ(why, "");
  EXPECT_EQ(effective_time_limit("", {}), find_method("hgs").default_time_limit_s);
}

TEST(Registry, OptionsAreDeclaredOnceAndEveryMethodOptionExists) {
  std::set<std::string> seen;
  for (const OptionSpec& s : option_table()) EXPECT_TRUE(seen.insert(s.name).second) << "declared twice: " << s.name;
  for (const MethodInfo& m : methods())
    for (const std::string& o : m.options) EXPECT_NE(find_option(o), nullptr) << m.name << " reads unknown " << o;
}

// Issue 32, item 5: what the experiment runner, the labeller and solve() need to know of a method is on its entry.
TEST(Registry, CapabilitiesAreOnTheMethodsEntries) {
  std::vector<std::string> exclusive, labellers;
  for (const MethodInfo& m : methods()) {
    if (m.cbc_exclusive) exclusive.push_back(m.name);
    if (m.labeller) labellers.push_back(m.name);
  }
  EXPECT_EQ(exclusive, (std::vector<std::string>{"milp", "exact"}));
  EXPECT_EQ(labellers, (std::vector<std::string>{"search", "milp", "exact"}));
  EXPECT_EQ(find_method("milp").bound_stats,
            (std::vector<std::string>{"best_bound", "gap", "lp_bound", "milp_objective"}));
  EXPECT_EQ(find_method("exact").bound_stats, (std::vector<std::string>{"best_bound", "gap", "cg_bound"}));
  EXPECT_TRUE(find_method("hgs").bound_stats.empty());
}

// A registered method brings the options only it reads; a second declaration of a name must be the same one.
TEST(Registry, ARegisteredMethodDeclaresItsOwnOptions) {
  const OptionSpec dial{"test-dial", OptionType::Integer, "a dial only the test method reads", "3", 1, 9};
  MethodInfo m = find_method("insertion");
  m.name = "test-declaring";
  m.options = {"test-dial"};
  m.declares = {dial};
  EXPECT_EQ(find_option("test-dial"), nullptr);
  const OptionSpec* seed = find_option("seed");
  register_method(m);
  ASSERT_NE(find_option("test-dial"), nullptr);
  EXPECT_EQ(find_option("test-dial")->max, 9);
  EXPECT_EQ(find_option("seed"), seed);  // the table grew without moving what it held
  MethodInfo twin = m;                   // the same declaration again: taken
  twin.name = "test-declaring-twin";
  EXPECT_NO_THROW(register_method(twin));
  MethodInfo clash = m;  // another declaration of the name: refused
  clash.name = "test-declaring-clash";
  clash.declares[0].max = 10;
  EXPECT_THROW(register_method(clash), InternalError);
  MethodInfo builtin = m;  // nor may a method redeclare an engine option
  builtin.name = "test-declaring-builtin";
  builtin.declares = {OptionSpec{"seed", OptionType::Integer, "another seed", "1", 0, 5}};
  EXPECT_THROW(register_method(builtin), InternalError);
  std::set<std::string> seen;
  for (const OptionSpec& s : option_table()) EXPECT_TRUE(seen.insert(s.name).second) << "declared twice: " << s.name;
}

TEST(Registry, UnknownMethodAndForeignOptionsAreInputErrors) {
  const Instance inst = testing::worked_example();
  SolveRequest r;
  r.method = "nope";
  EXPECT_THROW(solve(inst, r), InputError);
  r.method = "insertion";
  r.options.set("seed", uint64_t{3});
  try {
    solve(inst, r);
    FAIL() << "insertion took --seed";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "--seed");
    EXPECT_NE(std::string(e.what()).find("search or hgs or milp"), std::string::npos) << e.what();
  }
}

// Issue 31, item 13: population sizes are bounded, by the option's range and by population x users (each
// member holds a tour of all users), and the refusal names the option.
TEST(Registry, EvolutionaryPopulationsAreBoundedNamingTheOption) {
  EXPECT_THROW(parse_option(*find_option("population"), "100001"), InputError);
  testing::RandomInstanceOptions ro;
  ro.users = 300;
  ro.vehicles = 60;
  const Instance inst = io::build_instance(testing::random_instance_spec(1, ro));
  for (const std::string method : {"nsga2", "moead"}) {
    SolveRequest r;
    r.method = method;
    r.options.set("population", int64_t{100000});  // 3e7 genes > 2e7
    const auto t0 = std::chrono::steady_clock::now();
    try {
      solve(inst, r);
      FAIL() << method << " took a population of 100000 x 300 users";
    } catch (const InputError& e) {
      EXPECT_EQ(e.path(), "--population");
      EXPECT_NE(std::string(e.what()).find("at most 66666 for this day"), std::string::npos) << e.what();
    }
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);  // refused at once
  }
}

TEST(Options, ValuesAreParsedAndRangeCheckedByName) {
  const OptionSpec& limit = *find_option("time-limit");
  EXPECT_EQ(std::get<double>(parse_option(limit, "2.5")), 2.5);
  for (const char* bad : {"nan", "inf", "-1", "", "3s", "1e400"}) {
    try {
      parse_option(limit, bad);
      FAIL() << "accepted --time-limit " << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(e.path(), "--time-limit");
    }
  }
  const OptionSpec& seed = *find_option("seed");
  EXPECT_EQ(std::get<uint64_t>(parse_option(seed, "18446744073709551615")), UINT64_MAX);
  EXPECT_THROW(parse_option(seed, "-1"), InputError);
  EXPECT_THROW(parse_option(seed, "18446744073709551616"), InputError);
  const OptionSpec& iters = *find_option("max-iterations");
  EXPECT_THROW(parse_option(iters, "-5"), InputError);
  EXPECT_EQ(std::get<int64_t>(parse_option(iters, "0")), 0);
  EXPECT_THROW(parse_option(*find_option("threads"), "0"), InputError);
  EXPECT_THROW(parse_option(*find_option("big-m"), "nan"), InputError);
  // Found by the issue 8 review: a bound compared as a double let 4e18 + 1
  // through; strtod took hexadecimal; --big-m up to 1e12 gave wrong answers.
  EXPECT_THROW(parse_option(iters, "4000000000000000001"), InputError);
  EXPECT_EQ(std::get<int64_t>(parse_option(iters, "4000000000000000000")), 4000000000000000000);
  for (const char* bad : {"0x10", " 5", "5 ", "1e3s"}) EXPECT_THROW(parse_option(limit, bad), InputError) << bad;
  EXPECT_EQ(std::get<double>(parse_option(limit, "1e3")), 1000.0);
  const OptionSpec& big_m = *find_option("big-m");
  EXPECT_EQ(std::get<double>(parse_option(big_m, "100000")), 1e5);
  for (const char* bad : {"1e6", "1e12", "0.5", "0"}) {
    try {
      parse_option(big_m, bad);
      FAIL() << "accepted --big-m " << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("[1, 100000]"), std::string::npos) << e.what();
    }
  }
}

TEST(Weights, ParseOverridesOnlyTheNamedWeights) {
  const Weights w = parse_weights("max=0,travel=1", Weights{});
  EXPECT_EQ(w, (Weights{1, 0.1, 1, 0}));
  EXPECT_THROW(parse_weights("speed=1", Weights{}), InputError);
  EXPECT_THROW(parse_weights("max=-1", Weights{}), InputError);
  EXPECT_THROW(parse_weights("max=nan", Weights{}), InputError);
  EXPECT_THROW(parse_weights("max", Weights{}), InputError);
  EXPECT_THROW(parse_weights("travel=1,travel=2", Weights{}), InputError);  // not "last wins"
  EXPECT_THROW(parse_weights("mean=0,max=0", Weights{}), InputError);       // nothing to minimise
  EXPECT_THROW(parse_weights("travel=0,stay=0", Weights{}), InputError);
  EXPECT_EQ(parse_weights(format_weights({0.3, 0.7, 2, 0.125}), Weights{}), (Weights{0.3, 0.7, 2, 0.125}));
}

// The same Instance object, scored and solved under other weights: nothing
// is rebuilt, and the evaluator's figures follow the weights by hand.
TEST(Weights, ChangeWithoutRebuildingTheInstance) {
  const Instance inst = testing::worked_example();
  Solution plan;
  plan.routes = {{0, {1, 2}}, {1, {3, 4}}};  // SPEC §3: OT 15.8 and 20.0
  const Evaluation base = evaluate(inst, plan);
  EXPECT_NEAR(base.objective, 35.8 / 3 + 20.0, 1e-9);
  // travel only: v1 travel 17, v2 travel 21; max only.
  const Evaluation travel_max = evaluate(inst, plan, Objective({1, 0, 0, 1}));
  EXPECT_NEAR(travel_max.objective, 21.0, 1e-9);
  EXPECT_EQ(travel_max.weights, (Weights{1, 0, 0, 1}));
  // mean of stay only: (5 + 11) / 3.
  EXPECT_NEAR(evaluate(inst, plan, Objective({0, 1, 1, 0})).objective, 16.0 / 3, 1e-9);

  for (const char* method : {"search", "milp"}) {
    SolveRequest r;
    r.method = method;
    r.weights = Weights{1, 0, 0, 1};  // minimise the longest route's travel
    if (std::string(method) == "search") r.options.set("max-iterations", int64_t{200});
    const SolveReport rep = solve(inst, r);
    ASSERT_TRUE(rep.solution) << method;
    EXPECT_EQ(rep.evaluation->weights, (Weights{1, 0, 0, 1}));
    EXPECT_NEAR(rep.evaluation->objective, evaluate(inst, *rep.solution, Objective({1, 0, 0, 1})).objective, 1e-12);
    EXPECT_LE(rep.evaluation->objective, 21.0 + 1e-9) << method;  // at least as good as the SPEC plan
  }
}

TEST(Stop, IterationBudgetWithoutTimeLimitIsNotCut) {
  testing::RandomInstanceOptions ro;
  ro.users = 40;
  ro.vehicles = 14;
  ro.horizon = 180;
  const Instance inst = io::build_instance(testing::random_instance_spec(3, ro));
  SolveRequest r;
  r.options.set("max-iterations", int64_t{5000});  // well over the search's 2 s default on this machine
  const SolveReport rep = solve(inst, r);
  EXPECT_TRUE(std::isinf(rep.time_limit_s));
  if (rep.solution) {
    EXPECT_EQ(rep.iterations, 5000);
    EXPECT_EQ(rep.stop_reason, StopReason::IterationLimit);
  }
}

TEST(Stop, NoImprovementLimitStopsTheSearch) {
  const Instance inst = testing::worked_example();
  SolveRequest r;
  r.options.set("max-no-improvement", int64_t{25});
  const SolveReport rep = solve(inst, r);
  ASSERT_TRUE(rep.solution);
  EXPECT_EQ(rep.stop_reason, StopReason::NoImprovement);
  EXPECT_LT(rep.iterations, 1000);
  EXPECT_GE(rep.iterations, 25);
}

TEST(Stop, TokenTripsOnTimeAndKeepsTheFirstReason) {
  StopToken t({.time_limit_s = 0.05});
  EXPECT_FALSE(t.stop_requested());
  std::this_thread::sleep_for(std::chrono::milliseconds(60));
  EXPECT_TRUE(t.stop_requested());
  EXPECT_EQ(t.reason(), StopReason::TimeLimit);
  t.request_stop();
  EXPECT_EQ(t.reason(), StopReason::TimeLimit);
  StopToken n({.max_iterations = 2});
  EXPECT_FALSE(n.after_iteration(false));
  EXPECT_TRUE(n.after_iteration(false));
  EXPECT_EQ(n.reason(), StopReason::IterationLimit);
}

// An interrupt flag set from another thread (as a signal handler would)
// ends every method promptly with its best plan, marked interrupted.
TEST(Stop, InterruptReturnsTheBestPlanPromptly) {
  testing::RandomInstanceOptions ro;
  ro.users = 30;
  ro.vehicles = 12;
  ro.horizon = 150;
  const Instance inst = io::build_instance(testing::random_instance_spec(4, ro));
  for (const char* method : {"search", "milp"}) {
    std::atomic<bool> flag{false};
    SolveRequest r;
    r.method = method;
    r.interrupt = &flag;
    r.options.set("time-limit", 300.0);
    std::thread trigger([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(1500));
      flag.store(true);
    });
    const SolveReport rep = solve(inst, r);
    trigger.join();
    EXPECT_EQ(rep.stop_reason, StopReason::Interrupted) << method;
    EXPECT_LT(rep.seconds, 1.5 + 3.0) << method;
    if (rep.solution) {
      EXPECT_EQ(rep.status, Status::Interrupted) << method;
      EXPECT_EQ(rep.solution->status, Status::Interrupted);
      EXPECT_TRUE(rep.evaluation->feasible);
    }
  }
}

// Issue 31, item 13: every method's set-up polls the stop token or is bounded. A stop requested before the solve
// starts (SIGTERM on a queued request, a service hang-up) on a day as large as each method takes: the method
// answers within a bound measured at a few times its set-up (this 2-core machine: search 0.1 s and hgs 0.2 s at
// N = 1000, milp 0.3 s at N = 100, exact 0.05 s at N = 64), with its first plan marked interrupted.
TEST(Stop, AStopAtOnceOnALargeDayIsHonouredByEachMethodsSetUp) {
  struct Case {
    const char* method;
    int users;
    double bound_s;
  };
  for (const Case& c : {Case{"search", 1000, 2.0}, Case{"hgs", 1000, 2.0}, Case{"milp", 100, 3.0},
                        Case{"exact", 64, 2.0}, Case{"insertion", 1000, 2.0}}) {
    testing::RandomInstanceOptions ro;
    ro.users = c.users;
    ro.vehicles = c.users / 2;
    ro.side_km = 20;
    ro.horizon = 300;
    ro.incompatible_pairs = c.users / 10;
    const Instance inst = io::build_instance(testing::random_instance_spec(31, ro));
    const std::atomic<bool> interrupted{true};
    SolveRequest r;
    r.method = c.method;
    r.interrupt = &interrupted;
    if (std::string(c.method) != "insertion") r.options.set("time-limit", 600.0);
    const auto t0 = std::chrono::steady_clock::now();
    const SolveReport rep = solve(inst, r);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_LT(s, c.bound_s) << c.method << " at N = " << c.users;
    std::string notes;
    for (const std::string& n : rep.notes) notes += n + "; ";
    ASSERT_TRUE(rep.solution) << c.method << ": no plan (" << to_string(rep.status) << "): " << notes;
    EXPECT_TRUE(rep.evaluation->feasible) << c.method;
    if (std::string(c.method) != "insertion") {
      EXPECT_EQ(rep.stop_reason, StopReason::Interrupted) << c.method;
      EXPECT_EQ(rep.status, Status::Interrupted) << c.method;
    }
  }
}

TEST(Progress, ArrivesAtASteadyRate) {
  const Instance inst = testing::worked_example();
  SolveRequest r;
  r.options.set("time-limit", 2.5);
  r.progress_interval_s = 0.5;
  std::vector<double> at;
  r.on_progress = [&](const ProgressEvent& e) { at.push_back(e.seconds); };
  solve(inst, r);
  ASSERT_GE(at.size(), 4u);
  for (size_t i = 1; i < at.size(); ++i) EXPECT_GE(at[i] - at[i - 1], 0.5 - 1e-9);
}

// The day: one car with seats for all, users a, b, c, and a, c must not ride together.
InstanceSpec one_car_with_a_pair() {
  InstanceSpec s = testing::worked_example_spec();
  s.users.pop_back();
  s.vehicles = {{"car", 1, 3}};
  s.travel_minutes = std::vector<std::vector<double>>{{0, 5, 8, 6}, {5, 0, 4, 9}, {8, 4, 0, 7}, {6, 9, 7, 0}};
  s.incompatible = {{"a", "c"}};
  return s;
}

SolveReport solve_allowing_unassigned(const Instance& inst, long iterations = 200,
                                      const std::optional<Solution>& start = std::nullopt) {
  SolveRequest r;
  r.options.set("allow-unassigned", true);
  r.options.set("max-iterations", iterations);
  r.initial = start;
  return solve(inst, r);
}

// Users a fresh search (from the partial plan) leaves out on the relaxed day: the independent check of a hint.
size_t left_out_after(const Instance& inst, int user, const search::RelaxationHint& hint, const Solution& partial) {
  const Instance relaxed = io::build_instance(search::relaxed_spec(inst, user, hint));
  Solution start;
  start.routes = partial.routes;
  return solve_allowing_unassigned(relaxed, 300, start).unassigned.size();
}

TEST(AllowUnassigned, AnInfeasibleDayGivesThePartialPlanAndAHintThatAdmitsTheUserWhenApplied) {
  const Instance inst = io::build_instance(one_car_with_a_pair());
  SolveRequest plain;
  plain.options.set("max-iterations", 200L);
  EXPECT_FALSE(solve(inst, plain).solution);  // without the flag: no plan, as before

  const SolveReport rep = solve_allowing_unassigned(inst);
  EXPECT_EQ(rep.status, Status::Partial);
  ASSERT_TRUE(rep.solution);
  EXPECT_EQ(rep.solution->status, Status::Partial);
  ASSERT_EQ(rep.evaluation->violations.size(), 1u);  // only the user left out
  EXPECT_EQ(rep.evaluation->violations[0].kind, ViolationKind::Uncovered);
  ASSERT_EQ(rep.unassigned.size(), 1u);
  const search::UnassignedUser& left = rep.unassigned[0];
  EXPECT_TRUE(left.user == 1 || left.user == 3);  // a or c
  // No window move helps (the pair shares the only car either way): release the pair, or add a car.
  // (Releasing the pair needs the route re-ordered, c -> a -> b: the hint's short search finds that.)
  ASSERT_EQ(left.hints.size(), 2u);
  EXPECT_EQ(left.hints[0].kind, "pair");
  EXPECT_EQ(left.hints[0].partner, left.user == 1 ? 3 : 1);
  EXPECT_EQ(left.hints[1].kind, "vehicle");
  for (const search::RelaxationHint& h : left.hints) {
    const Instance relaxed = io::build_instance(search::relaxed_spec(inst, left.user, h));
    SolveRequest r;
    r.options.set("max-iterations", 200L);
    const SolveReport fixed = solve(relaxed, r);  // from scratch, not from the partial plan
    ASSERT_TRUE(fixed.solution) << h.detail;
    EXPECT_TRUE(fixed.evaluation->feasible) << h.detail;
  }
}

TEST(AllowUnassigned, AWindowMoveIsTheHintWhenTimeIsTheObstacle) {
  // One car; d's window opens at 08:30 and the car must be back by 08:55 (arrive_by 09:00): a, b, c fit, and d
  // would too if picked up earlier. Make d's window late enough that it cannot join after c.
  InstanceSpec s = testing::worked_example_spec();
  s.vehicles = {{"car", 1, 3}};
  s.users[3].pickup = 540;  // d at 09:00: window 08:50-09:10, back by 08:55 impossible even alone
  s.users[3].arrive_by = 600;
  for (auto& u : s.users) u.arrive_by = 540;
  const Instance inst = io::build_instance(s);
  const SolveReport rep = solve_allowing_unassigned(inst);
  ASSERT_EQ(rep.status, Status::Partial);
  ASSERT_EQ(rep.unassigned.size(), 1u);
  EXPECT_EQ(rep.unassigned[0].user, 4);
  ASSERT_FALSE(rep.unassigned[0].hints.empty());
  const search::RelaxationHint& h = rep.unassigned[0].hints[0];
  EXPECT_EQ(h.kind, "window");
  EXPECT_LT(h.minutes, 0);  // earlier
  EXPECT_EQ(left_out_after(inst, 4, h, *rep.solution), 0u) << h.detail;
  // d alone needs 08:44 at the latest (1 min task, 10 min home, back by 08:55): 6 minutes earlier at least.
  EXPECT_LE(h.minutes, -6) << h.detail;
  EXPECT_NE(h.detail.find("min earlier"), std::string::npos) << h.detail;
}

// Issue 34: six walking users, one car with three seats: three are left out, each with "one more vehicle"; the
// set-level hint says one more such car serves all three, and a day with that car is solved whole from scratch.
TEST(AllowUnassigned, OneMoreCarForAllIsSaidOnceWhenItServesEveryUserLeftOut) {
  InstanceSpec s;
  s.name = "six-for-three-seats";
  s.coords = CoordKind::Planar;
  s.facility = Point{0, 0};
  for (int i = 1; i <= 6; ++i) {
    UserSpec u;
    u.id = "u" + std::to_string(i);
    u.location = Point{1.0 * i, 0.5};
    u.pickup = 480 + 4 * i;
    u.arrive_by = 570;
    u.task = 1;
    s.users.push_back(u);
  }
  s.vehicles = {{"car", 0, 3}};
  const Instance inst = io::build_instance(s);
  const SolveReport rep = solve_allowing_unassigned(inst);
  ASSERT_EQ(rep.status, Status::Partial);
  ASSERT_EQ(rep.unassigned.size(), 3u);
  EXPECT_NE(rep.unassigned_set_hint.find("one more vehicle like car (0 wheelchair + 3 normal seats) serves all 3 "
                                         "users left out"),
            std::string::npos)
      << rep.unassigned_set_hint;
  for (const search::UnassignedUser& u : rep.unassigned)
    EXPECT_NE(rep.unassigned_set_hint.find(inst.user_id(u.user)), std::string::npos) << inst.user_id(u.user);
  InstanceSpec two = s;
  two.vehicles.push_back({"extra-1", 0, 3});
  SolveRequest r;
  r.options.set("max-iterations", 300L);
  const SolveReport whole = solve(io::build_instance(two), r);
  ASSERT_TRUE(whole.solution);
  EXPECT_TRUE(whole.evaluation->feasible);
  // One user left out: no "one more vehicle" for the set (the per-user hint says it all).
  InstanceSpec five = s;
  five.users.pop_back();
  five.users.pop_back();
  EXPECT_EQ(solve_allowing_unassigned(io::build_instance(five)).unassigned_set_hint.find("one more vehicle"),
            std::string::npos);
}

// docs/PROBLEM.md "Multi-trip": when a second trip per vehicle would serve everybody, the set-level hint says so
// (no other car needed); the day with params.max_trips 2 is then planned whole.
TEST(AllowUnassigned, ASecondTripThatServesEveryoneIsTheSetHint) {
  InstanceSpec s = testing::worked_example_spec();
  s.vehicles.resize(1);  // four users, three seats, one trip: one left out
  const SolveReport rep = solve_allowing_unassigned(io::build_instance(s));
  ASSERT_EQ(rep.status, Status::Partial);
  EXPECT_NE(rep.unassigned_set_hint.find("a second trip per vehicle (params.max_trips 2; nctd import --max-trips 2) "
                                         "serves every user"),
            std::string::npos)
      << rep.unassigned_set_hint;
  s.params.max_trips = 2;
  SolveRequest r;
  r.options.set("max-iterations", 300L);
  const SolveReport whole = solve(io::build_instance(s), r);
  ASSERT_TRUE(whole.solution);
  EXPECT_TRUE(whole.evaluation->feasible);
}

// Property: on random days the search cannot fully serve, every hint given admits its user into the partial plan.
TEST(AllowUnassigned, EveryHintAdmitsItsUserOnRandomInfeasibleDays) {
  int partial = 0, hints = 0;
  for (uint64_t seed = 1; seed <= 60 && partial < 15; ++seed) {
    testing::RandomInstanceOptions opt;
    opt.users = 8;
    opt.vehicles = 2;
    opt.incompatible_pairs = 4;
    const Instance inst = io::build_instance(testing::random_instance_spec(seed, opt));
    const SolveReport rep = solve_allowing_unassigned(inst, 100);
    if (rep.status != Status::Partial) continue;
    ++partial;
    for (const search::UnassignedUser& u : rep.unassigned)
      for (const search::RelaxationHint& h : u.hints) {
        ++hints;
        EXPECT_LT(left_out_after(inst, u.user, h, *rep.solution), rep.unassigned.size())
            << "seed " << seed << ": " << h.detail;
      }
  }
  EXPECT_GE(partial, 5);
  EXPECT_GE(hints, 5);
}

// --lock (SPEC §8 "Locks"): the locked routes are kept, the rest planned under the whole plan's objective.
Solution lock_plan(std::vector<Route> routes) {
  Solution s;
  s.routes = std::move(routes);
  return s;
}

TEST(Locks, TheLockedRouteIsKeptAndTheRestIsPlanned) {
  const Instance inst = testing::worked_example();
  Route v2{1, {3, 4}};  // c -> d on v2, as in SPEC §3's optimal plan
  v2.locked = true;
  SolveRequest r;
  r.options.set("max-iterations", 300L);
  r.lock = lock_plan({v2});
  const SolveReport rep = solve(inst, r);
  ASSERT_TRUE(rep.solution);
  EXPECT_TRUE(rep.evaluation->feasible);
  ASSERT_GE(rep.solution->routes.size(), 2u);
  EXPECT_EQ(rep.solution->routes[0], v2);                // first, unchanged
  EXPECT_NEAR(rep.evaluation->ot, 31.9333333333, 1e-6);  // the rest (a, b) planned as well as it can be
  // Locking a route with promised times keeps them: c at 08:10 makes the car wait at d (OT 20.5, SPEC §3 + 0.5).
  Route promised = v2;
  promised.pickups = {490, 510};
  r.lock = lock_plan({promised});
  const SolveReport kept = solve(inst, r);
  ASSERT_TRUE(kept.solution);
  EXPECT_EQ(kept.solution->routes[0].pickups, (std::vector<double>{490, 510}));
  EXPECT_NEAR(kept.evaluation->routes[0].ot, 20.5, 1e-9);
  // Routes of the lock plan that are not marked locked are not kept.
  r.lock = lock_plan({v2, Route{0, {2}}});
  EXPECT_EQ(solve(inst, r).solution->routes[0], v2);
}

TEST(Locks, LocksThatServeEverybodyLeaveNothingToPlan) {
  const Instance inst = testing::worked_example();
  Route v1{0, {1, 2}}, v2{1, {3, 4}};
  v1.locked = v2.locked = true;
  SolveRequest r;
  r.lock = lock_plan({v1, v2});
  const SolveReport rep = solve(inst, r);
  ASSERT_TRUE(rep.solution);
  EXPECT_EQ(rep.solution->routes, (std::vector<Route>{v1, v2}));
  EXPECT_NEAR(rep.evaluation->ot, 31.9333333333, 1e-6);
}

TEST(Locks, BadLocksAreInputErrorsNamingTheOption) {
  const Instance inst = testing::worked_example();
  auto refused = [&](std::vector<Route> routes, const std::string& expected) {
    for (Route& route : routes) route.locked = true;
    SolveRequest r;
    r.lock = lock_plan(std::move(routes));
    try {
      solve(inst, r);
      ADD_FAILURE() << "accepted; expected " << expected;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--lock"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  refused({Route{1, {2}}}, "capacity_wheelchair");  // b needs a wheelchair seat; v2 has none
  refused({Route{0, {1}}, Route{0, {3}}}, "vehicle v1 is locked in two routes");
  refused({Route{0, {1}}, Route{1, {1}}}, "user a is in two locked routes");
  refused({Route{kNoVehicle, {1}}}, "must name its vehicle");
  refused({Route{0, {1}}, Route{1, {3}}, Route{2, {4}}}, "hold every vehicle, but 1 users");
  refused({Route{0, {1}}, Route{1, {3}}, Route{2, {}}}, "hold every vehicle, but 2 users");  // v3 held back empty
  // The MILP and the exact method cannot price the locked routes: refused, not silently mis-optimised.
  for (const char* method : {"milp", "exact"}) {
    Route v2{1, {3, 4}};
    v2.locked = true;
    SolveRequest r;
    r.method = method;
    r.lock = lock_plan({v2});
    try {
      solve(inst, r);
      ADD_FAILURE() << method << " accepted --lock";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--lock"), std::string::npos) << e.what();
    }
  }
}

TEST(Locks, ALockedEmptyRouteHoldsItsVehicleBack) {
  const Instance inst = testing::worked_example();
  Route v3{2, {}};  // v3 may not be used
  v3.locked = true;
  SolveRequest r;
  r.options.set("max-iterations", 200L);
  r.lock = lock_plan({v3});
  const SolveReport rep = solve(inst, r);
  ASSERT_TRUE(rep.solution);
  for (const Route& route : rep.solution->routes) {
    if (route.vehicle == 2) {
      EXPECT_TRUE(route.users.empty());
    }
  }
  EXPECT_NEAR(rep.evaluation->ot, 31.9333333333, 1e-6);  // the optimum leaves v3 unused anyway
}

TEST(Objective, AFixedPartPricesTheWholePlan) {
  const Objective plain;
  const Objective o = plain.with_fixed({30, 20, 1});  // one locked route of OT 20 (sum 30 over its vehicles)
  // rest: 2 vehicles, routes of OT 10 and 15: mean over 3 vehicles (10 + 15 + 30) / 3, max(15, 20)
  EXPECT_DOUBLE_EQ(o.plan_cost(25, 15, 2), 55.0 / 3 + 20);
  EXPECT_DOUBLE_EQ(plain.plan_cost(25, 15, 2), 25.0 / 2 + 15);
  // delta agrees with plan_cost differences, below and across the fixed max.
  for (const auto& [mb, ma] : {std::pair{15.0, 18.0}, {15.0, 25.0}, {25.0, 15.0}, {22.0, 24.0}})
    EXPECT_NEAR(o.delta(25, mb, 27, ma, 2), o.plan_cost(27, ma, 2) - o.plan_cost(25, mb, 2), 1e-12);
}

// Property: locking one route of a good plan and planning the rest from that plan never makes the whole plan
// worse (the rest is priced as part of the whole), and the locked route comes back unchanged.
TEST(Locks, PlanningTheRestFromAGoodPlanNeverMakesTheWholeWorse) {
  int checked = 0;
  for (uint64_t seed = 1; seed <= 40 && checked < 15; ++seed) {
    testing::RandomInstanceOptions opt;
    opt.users = 9;
    opt.vehicles = 4;
    const Instance inst = io::build_instance(testing::random_instance_spec(seed, opt));
    SolveRequest first;
    first.options.set("max-iterations", 50L);
    const SolveReport base = solve(inst, first);
    if (!base.solution || base.solution->routes.size() < 2) continue;
    ++checked;
    Route locked = base.solution->routes[seed % base.solution->routes.size()];
    locked.locked = true;
    SolveRequest r;
    r.options.set("max-iterations", 200L);
    r.options.set("seed", seed);
    r.lock = lock_plan({locked});
    r.initial = base.solution;
    const SolveReport rep = solve(inst, r);
    ASSERT_TRUE(rep.solution) << "seed " << seed;
    EXPECT_TRUE(rep.evaluation->feasible);
    EXPECT_EQ(rep.solution->routes[0], locked) << "seed " << seed;
    EXPECT_LE(rep.evaluation->objective, base.evaluation->objective + 1e-9) << "seed " << seed;
  }
  EXPECT_GE(checked, 10);
}

}  // namespace
}  // namespace nctd
