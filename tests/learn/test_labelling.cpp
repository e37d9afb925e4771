// The labelling runner (learn/labelling.h): results independent of --jobs,
// shards merged byte for byte into the unsharded file, a stopped run that
// keeps every finished label and continues to the same file, and the
// refusals (journal of other settings, bad merges, bad options).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "core/evaluator.h"
#include "io/build_instance.h"
#include "io/instance_json.h"
#include "learn/label_set.h"
#include "learn/labelling.h"
#include "support/test_support.h"

namespace nctd::learn {
namespace {

namespace fs = std::filesystem;

// "" when equal, else the first line that differs in each (for a short failure message).
std::string first_difference(const std::string& a, const std::string& b) {
  if (a == b) return "";
  size_t line = 1, at = 0;
  while (at < a.size() && at < b.size() && a[at] == b[at]) line += a[at++] == '\n';
  const size_t from = a.rfind('\n', at == 0 ? 0 : at - 1);
  const size_t start = from == std::string::npos ? 0 : from + 1;
  return "line " + std::to_string(line) + " differs from character " + std::to_string(at - start) + ": \"" +
         a.substr(at, 60) + "\" vs \"" + b.substr(at, 60) + "\"";
}

size_t lines_of(const std::string& text) { return static_cast<size_t>(std::count(text.begin(), text.end(), '\n')); }

class Labelling : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("nctd-labelling-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string text(const std::string& name) const { return testing::read_file(path(name)); }

  // Six small generated days, labelled by the search on an iteration budget
  // (deterministic), into `output`.
  LabellingRequest request(const std::string& output, int jobs = 1) const {
    LabellingRequest r;
    r.source.kind = LabelSource::Kind::Generated;
    r.source.family = "uniform";
    r.source.users = 8;
    r.source.count = 6;
    r.source.first_seed = 11;
    r.source.side_km = 12;
    r.options.set("max-iterations", int64_t{300});
    r.jobs = jobs;
    r.output = path(output);
    return r;
  }
  fs::path dir_;
};

TEST_F(Labelling, OneJobAndTwoJobsWriteTheSameSet) {
  const LabellingSummary one = run_labelling(request("one.jsonl", 1));
  const LabellingSummary two = run_labelling(request("two.jsonl", 2));
  EXPECT_FALSE(one.interrupted);
  EXPECT_EQ(two.jobs, 2);
  EXPECT_EQ(one.counts.done, 6);
  EXPECT_EQ(one.counts.without_plan, 0);
  EXPECT_EQ(lines_of(text("one.jsonl")), 7u);
  EXPECT_EQ(
      first_difference(testing::without_runtimes(text("one.jsonl")), testing::without_runtimes(text("two.jsonl"))), "");
  EXPECT_FALSE(fs::exists(path("one.jsonl.partial")));  // removed once the set is in place
  // A finished set reads back, every record valid, each with a sequence.
  const LabelSet set = read_label_set(path("one.jsonl"));
  ASSERT_EQ(set.records.size(), 6u);
  for (const LabelRecord& r : set.records) {
    EXPECT_TRUE(r.sequence) << r.name;
    EXPECT_EQ(r.seed, 1u);
  }
  EXPECT_EQ(set.records[0].name, "uniform-8-0011");
  EXPECT_EQ(set.header.labeller.options["max-iterations"], 300);
  EXPECT_TRUE(set.header.labeller.options["time-limit"].is_null());  // an iteration budget runs without one
}

TEST_F(Labelling, SequencesListRoutesByTheirFirstPickupUnlessAskedForThePlansOrder) {
  // Same plans (same labeller, same seed), two orders: the canonical one has
  // every day's routes by the minute of their first pickup, on vehicles
  // 0..R-1 (the generated fleets are homogeneous); both keep the objective.
  LabellingRequest canonical = request("canonical.jsonl"), planned = request("planned.jsonl");
  planned.route_order = RouteOrder::PlanVehicles;
  run_labelling(canonical);
  run_labelling(planned);
  const LabelSet a = read_label_set(path("canonical.jsonl")), b = read_label_set(path("planned.jsonl"));
  EXPECT_EQ(a.header.route_order, RouteOrder::FirstPickup);
  EXPECT_EQ(b.header.route_order, RouteOrder::PlanVehicles);
  int reordered = 0;
  for (size_t i = 0; i < a.records.size(); ++i) {
    ASSERT_TRUE(a.records[i].sequence && b.records[i].sequence);
    EXPECT_NEAR(a.records[i].objective->weighted, b.records[i].objective->weighted, 1e-9);
    const Instance inst = io::build_instance(a.records[i].instance);
    Solution plan;
    plan.routes = *a.records[i].routes;
    const Evaluation ev = evaluate(inst, plan);
    for (size_t r = 1; r < ev.routes.size(); ++r)
      EXPECT_LE(ev.routes[r - 1].schedule.pickups.front(), ev.routes[r].schedule.pickups.front())
          << a.records[i].name << " route " << r;
    reordered += *a.records[i].sequence != *b.records[i].sequence;
  }
  EXPECT_GT(reordered, 0) << "the search's own vehicle order happened to be canonical on every day";
}

TEST_F(Labelling, MergedShardsEqualTheUnshardedSetByteForByte) {
  run_labelling(request("all.jsonl"));
  LabellingRequest first = request("s1.jsonl"), second = request("s2.jsonl");
  first.shard = Shard{1, 2};
  second.shard = Shard{2, 2};
  run_labelling(first);
  run_labelling(second);
  EXPECT_EQ(lines_of(text("s1.jsonl")), 4u);  // indices 0, 2, 4
  EXPECT_NE(text("s1.jsonl").find("\"shard\":\"1/2\""), std::string::npos);
  const MergeSummary merged = merge_label_sets({path("s2.jsonl"), path("s1.jsonl")}, path("merged.jsonl"), false);
  EXPECT_EQ(merged.records, 6);
  EXPECT_EQ(
      first_difference(testing::without_runtimes(text("merged.jsonl")), testing::without_runtimes(text("all.jsonl"))),
      "");
}

TEST_F(Labelling, AStoppedRunKeepsItsLabelsAndTheRerunWritesTheSameSet) {
  run_labelling(request("whole.jsonl"));
  LabellingRequest stopped = request("resumed.jsonl", 2);
  stopped.stop_after_records = 3;
  const LabellingSummary s = run_labelling(stopped);
  EXPECT_TRUE(s.interrupted);
  EXPECT_FALSE(fs::exists(path("resumed.jsonl")));
  const std::string journal = text("resumed.jsonl.partial");
  const size_t kept = lines_of(journal) - 1;
  EXPECT_GE(kept, 3u);  // every finished label, the third and any that finished beside it
  EXPECT_LT(kept, 5u);
  // A crash mid-write leaves a torn line: the rerun drops it.
  std::ofstream(path("resumed.jsonl.partial"), std::ios::app) << "{\"index\":5,\"name\":\"unif";
  // Continue, and stop again after one more label: the torn line is gone
  // and every line of the journal is a whole JSON object.
  LabellingRequest once_more = request("resumed.jsonl", 1);
  once_more.stop_after_records = 1;
  EXPECT_TRUE(run_labelling(once_more).interrupted);
  const std::string continued = text("resumed.jsonl.partial");
  EXPECT_EQ(lines_of(continued), kept + 2);
  for (size_t at = 0; at < continued.size();) {
    const size_t end = continued.find('\n', at);
    EXPECT_TRUE(nlohmann::json::accept(continued.substr(at, end - at))) << continued.substr(at, 80);
    at = end + 1;
  }
  std::vector<LabelProgress> progress;
  LabellingRequest rerun = request("resumed.jsonl", 2);
  rerun.on_progress = [&](const LabelProgress& p) { progress.push_back(p); };
  const LabellingSummary done = run_labelling(rerun);
  EXPECT_FALSE(done.interrupted);
  EXPECT_EQ(done.counts.kept, static_cast<int>(kept) + 1);
  EXPECT_EQ(done.counts.done, 6);
  ASSERT_FALSE(progress.empty());
  EXPECT_EQ(progress.front().done, static_cast<int>(kept) + 1);
  EXPECT_EQ(progress.back().done, 6);
  EXPECT_EQ(first_difference(testing::without_runtimes(text("resumed.jsonl")),
                             testing::without_runtimes(text("whole.jsonl"))),
            "");
  // The kept records are taken over as they were (runtime included), not redone.
  const std::string final_text = text("resumed.jsonl");
  for (size_t at = journal.find('\n') + 1; at < journal.size();) {
    const size_t end = journal.find('\n', at);
    EXPECT_NE(final_text.find(journal.substr(at, end - at + 1)), std::string::npos);
    at = end + 1;
  }
}

TEST_F(Labelling, AJournalOfOtherSettingsIsRefusedNamingTheField) {
  LabellingRequest stopped = request("set.jsonl");
  stopped.stop_after_records = 1;
  run_labelling(stopped);
  LabellingRequest other = request("set.jsonl");
  other.options.set("max-iterations", int64_t{400});
  try {
    run_labelling(other);
    ADD_FAILURE() << "continued a journal made with other settings";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("labeller.options.max-iterations is 300 there, 400 in this run"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("remove the journal"), std::string::npos) << e.what();
  }
  LabellingRequest sharded = request("set.jsonl");
  sharded.shard = Shard{1, 2};
  EXPECT_THROW(run_labelling(sharded), InputError);
}

TEST_F(Labelling, AnExistingSetIsReplacedOnlyWithForce) {
  run_labelling(request("set.jsonl"));
  try {
    run_labelling(request("set.jsonl"));
    ADD_FAILURE() << "replaced a finished set";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("use --force"), std::string::npos) << e.what();
  }
  LabellingRequest forced = request("set.jsonl");
  forced.force = true;
  EXPECT_NO_THROW(run_labelling(forced));
}

TEST_F(Labelling, MergeRefusesMissingDuplicateAndForeignShards) {
  LabellingRequest first = request("s1.jsonl"), second = request("s2.jsonl"), other_seed = request("x2.jsonl");
  first.shard = Shard{1, 2};
  second.shard = Shard{2, 2};
  other_seed.shard = Shard{2, 2};
  other_seed.options.set("seed", uint64_t{2});
  run_labelling(first);
  run_labelling(second);
  run_labelling(other_seed);
  run_labelling(request("all.jsonl"));
  auto merge_error = [&](const std::vector<std::string>& names) -> std::string {
    std::vector<std::string> inputs;
    for (const std::string& n : names) inputs.push_back(path(n));
    try {
      merge_label_sets(inputs, path("out.jsonl"), true);
    } catch (const InputError& e) {
      return e.what();
    }
    return "merged";
  };
  EXPECT_NE(merge_error({"s1.jsonl"}).find("index 1 (uniform-8-0012) is in no input"), std::string::npos);
  EXPECT_NE(merge_error({"s1.jsonl", "s1.jsonl"}).find("holds shard 1/2, as"), std::string::npos);
  EXPECT_NE(merge_error({"all.jsonl", "s2.jsonl"}).find("index: 1 (uniform-8-0012) is also in"), std::string::npos);
  const std::string foreign = merge_error({"s1.jsonl", "x2.jsonl"});
  EXPECT_NE(foreign.find("labeller.options.seed is 2 here, 1 there"), std::string::npos) << foreign;
  EXPECT_EQ(merge_error({"s1.jsonl", "s2.jsonl"}), "merged");
  // A journal (an unfinished shard) is not a finished set.
  LabellingRequest stopped = request("part.jsonl");
  stopped.shard = Shard{2, 2};
  stopped.stop_after_records = 1;
  run_labelling(stopped);
  EXPECT_NE(merge_error({"s1.jsonl", "part.jsonl.partial"}).find("not a finished set"), std::string::npos);
}

TEST_F(Labelling, BadRequestsAreRefusedBeforeAnySolveNamingTheOption) {
  auto error_path = [&](const LabellingRequest& r) -> std::string {
    try {
      run_labelling(r);
    } catch (const InputError& e) {
      return e.path();
    }
    return "accepted";
  };
  LabellingRequest r = request("x.jsonl");
  r.jobs = -1;
  EXPECT_EQ(error_path(r), "--jobs");
  r = request("x.jsonl");
  r.source.count = 0;
  EXPECT_EQ(error_path(r), "--count");
  r = request("x.jsonl");
  r.source.family = "nowhere";
  EXPECT_EQ(error_path(r), "--family");
  r = request("x.jsonl");
  r.method = "insertion";
  EXPECT_EQ(error_path(r), "--method");
  r = request("x.jsonl");
  r.options.set("threads", int64_t{2});  // a milp option
  EXPECT_EQ(error_path(r), "--threads");
  r = request("x.jsonl");
  r.shard = Shard{3, 2};
  EXPECT_EQ(error_path(r), "--shard");
  r = request("x.jsonl");
  r.shard = Shard{1, 7};  // more shards than instances
  EXPECT_EQ(error_path(r), "--shard");
  r = request("x.jsonl");
  r.method = "milp";
  r.options = {};
  r.jobs = 2;
  EXPECT_EQ(error_path(r), "--jobs");
  r = request("x.jsonl");
  r.source.users = 0;
  EXPECT_EQ(error_path(r), "-n");
  EXPECT_FALSE(fs::exists(path("x.jsonl.partial")));
}

TEST(LabellerSettings, RecordEveryOptionUsedWithItsDefault) {
  const LabellerSettings search = labeller_settings("search", {});
  EXPECT_EQ(search.options.dump(),
            R"({"max-iterations":null,"max-no-improvement":null,"neighbours":20,"seed":1,"time-limit":2})");
  engine::OptionValues given;
  given.set("time-limit", 0.5);
  given.set("seed", uint64_t{9});
  const LabellerSettings milp = labeller_settings("milp", given);
  EXPECT_EQ(milp.options.dump(),
            R"({"big-m":300,"no-warm-start":false,"seed":9,"strengthen":false,"threads":1,"tight-big-m":false,)"
            R"("time-limit":0.5,"use-all-vehicles":false})");
  engine::OptionValues export_lp;
  export_lp.set("export-lp", std::string("m.lp"));
  EXPECT_THROW(labeller_settings("milp", export_lp), InputError);
}

// Instance files: the milp labeller on the worked example (optimal, and its
// sequence), a day no plan can serve (recorded, counted, not dropped), and a
// day whose plan no seat-fitting vehicle order can hold (no sequence, a note).
TEST_F(Labelling, FilesGetRecordsEvenWithoutAPlanOrASequence) {
  auto save = [&](const std::string& name, const InstanceSpec& spec) {
    const std::string p = path(name);
    std::ofstream(p) << io::instance_to_json(spec).dump(2);
    return p;
  };
  const std::string worked = save("worked.json", testing::worked_example_spec());
  InstanceSpec late = testing::worked_example_spec();
  late.name = "too-late";
  late.users[3].arrive_by = 525;  // d: picked up at 08:30 at the earliest, back at 08:41 > 08:45 - beta
  const std::string unservable = save("late.json", late);
  InstanceSpec seats = testing::worked_example_spec();
  seats.name = "wheelchair-last";
  seats.users = {seats.users[1]};                        // b alone, in a wheelchair
  seats.vehicles = {{"walkers", 0, 2}, {"lift", 1, 0}};  // only the second vehicle can take b
  seats.travel_minutes = std::vector<std::vector<double>>{{0, 8}, {8, 0}};
  const std::string wheelchair = save("seats.json", seats);

  LabellingRequest r;
  r.source.kind = LabelSource::Kind::Files;
  r.files = {worked, unservable, wheelchair};
  r.source.count = 3;
  r.method = "milp";
  r.options.set("time-limit", 20.0);
  r.output = path("files.jsonl");
  const LabellingSummary s = run_labelling(r);
  EXPECT_EQ(s.counts.done, 3);
  EXPECT_EQ(s.counts.without_plan, 1);
  EXPECT_EQ(s.counts.without_sequence, 1);
  const LabelSet set = read_label_set(r.output);
  ASSERT_EQ(set.records.size(), 3u);
  EXPECT_EQ(set.header.source.kind, LabelSource::Kind::Files);
  EXPECT_EQ(set.records[0].status, Status::Optimal);
  EXPECT_NEAR(set.records[0].objective->ot, 31.9333333333, 1e-6);
  // a-b and b-a tie (both 15.8): the routes are {a, b} on v1, then {c, d} on v2.
  std::vector<int> seq = *set.records[0].sequence;
  ASSERT_EQ(seq.size(), 6u);
  std::sort(seq.begin(), seq.begin() + 2);
  std::sort(seq.begin() + 3, seq.begin() + 5);
  EXPECT_EQ(seq, (std::vector<int>{1, 2, 0, 3, 4, 0}));
  EXPECT_FALSE(set.records[1].has_plan());
  EXPECT_NE(set.records[1].note, "");
  EXPECT_TRUE(set.records[2].has_plan());
  EXPECT_FALSE(set.records[2].sequence);
  EXPECT_NE(set.records[2].note.find("seats"), std::string::npos) << set.records[2].note;
}

}  // namespace
}  // namespace nctd::learn
