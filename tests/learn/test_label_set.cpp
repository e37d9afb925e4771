// The label-set file (learn/label_set.h): records written and read back
// equal, structural errors named by JSON path and line, meaning checked
// (feasible plan, recorded objective, sequence = routes), finished sets
// complete and in index order.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/errors.h"
#include "core/evaluator.h"
#include "io/json_text.h"
#include "learn/label_set.h"
#include "learn/sequence.h"
#include "support/test_support.h"

namespace nctd::learn {
namespace {

namespace fs = std::filesystem;

LabelSetHeader test_header(int count) {
  LabelSetHeader h;
  h.source.kind = LabelSource::Kind::Files;
  h.source.count = count;
  h.labeller.method = "search";
  h.labeller.options = {{"max-iterations", 100}, {"seed", 7}, {"time-limit", nullptr}};
  h.nctd_version = "test";
  return h;
}

InstanceSpec named(const std::string& name) {
  InstanceSpec s = testing::worked_example_spec();
  s.name = name;
  return s;
}

// The worked example's optimal plan (v1: a-b, v2: c-d), as a labeller would record it.
LabelRecord planned_record(int index) {
  LabelRecord r;
  r.index = index;
  r.name = "day-" + std::to_string(index);
  r.instance = named(r.name);
  r.status = Status::Optimal;
  Solution plan;
  plan.routes = {{0, {1, 2}}, {1, {3, 4}}};
  const Evaluation ev = evaluate(testing::worked_example(), plan);
  r.objective = LabelObjective{ev.mean_ot, ev.max_ot, ev.ot, ev.objective};
  r.routes = plan.routes;
  r.sequence = plan_to_sequence(plan);
  r.runtime_ms = 12.5;
  r.seed = 7;
  return r;
}

LabelRecord unsolved_record(int index) {
  LabelRecord r;
  r.index = index;
  r.name = "day-" + std::to_string(index);
  r.instance = named(r.name);
  r.status = Status::NoSolution;
  r.note = "the labeller found no feasible plan";
  r.runtime_ms = 3;
  r.seed = 7;
  return r;
}

class LabelSetFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("nctd-labelset-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const std::string p = (dir_ / name).string();
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  fs::path dir_;
};

TEST_F(LabelSetFile, RoundTripGivesEqualRecords) {
  LabelSet set;
  set.header = test_header(3);
  set.header.shard = Shard{1, 1};
  LabelRecord no_sequence = planned_record(2);
  no_sequence.status = Status::Feasible;
  no_sequence.sequence.reset();
  no_sequence.note = "no assignment fits";
  no_sequence.seed.reset();
  set.records = {planned_record(0), unsolved_record(1), no_sequence};
  const std::string text = label_set_text(set);
  const LabelSet back = read_label_set(write("set.jsonl", text));
  EXPECT_EQ(back.header, set.header);
  ASSERT_EQ(back.records.size(), 3u);
  for (size_t k = 0; k < 3; ++k) EXPECT_EQ(back.records[k], set.records[k]) << "record " << k;
  EXPECT_EQ(label_set_text(back), text);  // and the same bytes again
  // One line per record, the header first.
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 4);
  EXPECT_EQ(text.rfind("{\"format\":\"nctd-labels/1\"", 0), 0u);
}

TEST_F(LabelSetFile, RecordErrorsNameTheJsonPathAndTheLine) {
  LabelSet set;
  set.header = test_header(1);
  set.records = {planned_record(0)};
  const std::string good = label_set_text(set);
  auto refused = [&](const std::string& from, const std::string& to, const std::string& words) {
    std::string text = good;
    const size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    try {
      read_label_set(write("bad.jsonl", text));
      ADD_FAILURE() << "accepted " << to;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  refused("{\"vehicle\":\"v1\"", "{\"vehicle\":\"v9\"", "routes[0].vehicle: unknown vehicle id \"v9\"");
  refused("\"sequence\":[1,2,0,3,4,0]", "\"sequence\":[1,2,0,4,3,0]", "sequence: does not give the record's routes");
  refused("\"sequence\":[1,2,0,3,4,0]", "\"sequence\":[1,2,0,3,3,0]", "sequence[4]: user 3 (\"c\") again");
  refused("\"ot\":31.93", "\"ot\":32.93", "objective.ot: recorded 32.93");
  refused("\"status\":\"optimal\"", "\"status\":\"interrupted\"", "status: expected feasible, optimal");
  refused("\"pickup\":\"08:00\"", "\"pickup\":\"8:0\"", "instance.users[0].pickup");
  refused("\"index\":0", "\"index\":0,\"extra\":1", "unknown key \"extra\"");
  refused("\"users\":[\"a\",\"b\"]", "\"users\":[\"a\",\"c\",\"b\"]", "routes: the plan is infeasible");
  refused("\"name\":\"day-0\",\"status\"", "\"name\":\"day-9\",\"status\"", "name: \"day-9\" but the instance");
}

TEST_F(LabelSetFile, TheUnchangedRecordIsAccepted) {
  LabelSet set;
  set.header = test_header(1);
  set.records = {planned_record(0)};
  EXPECT_NO_THROW(read_label_set(write("ok.jsonl", label_set_text(set))));
}

TEST_F(LabelSetFile, AFinishedSetHoldsEveryIndexOnceInOrder) {
  LabelSet set;
  set.header = test_header(3);
  set.records = {planned_record(0), unsolved_record(1), planned_record(2)};
  const std::string text = label_set_text(set);
  const std::string header = text.substr(0, text.find('\n') + 1);
  const std::string r0 = record_line(set.records[0]), r1 = record_line(set.records[1]),
                    r2 = record_line(set.records[2]);
  auto error_of = [&](const std::string& body) -> std::string {
    try {
      read_label_set(write("set.jsonl", body));
    } catch (const InputError& e) {
      return e.what();
    }
    return "accepted";
  };
  EXPECT_NE(error_of(header + r0 + r2).find("index: expected 1, got 2"), std::string::npos);
  EXPECT_NE(error_of(header + r1 + r0 + r2).find("expected 0, got 1"), std::string::npos);
  EXPECT_NE(error_of(header + r0 + r1).find("holds 2 of the 3 records"), std::string::npos);
  EXPECT_NE(error_of(header + r0 + r1 + r2.substr(0, 40)).find("not terminated"), std::string::npos);
  EXPECT_NE(error_of("").find("empty file"), std::string::npos);
  EXPECT_EQ(error_of(header + r0 + r1 + r2), "accepted");
  // A shard holds only its indices: 2/2 of 3 is index 1.
  LabelSet shard;
  shard.header = test_header(3);
  shard.header.shard = Shard{2, 2};
  shard.records = {unsolved_record(1)};
  EXPECT_EQ(read_label_set(write("shard.jsonl", label_set_text(shard))).records.size(), 1u);
  shard.records = {unsolved_record(0)};
  EXPECT_THROW(label_set_text(shard), InputError);
}

TEST(LabelSetHeader, DifferenceNamesTheField) {
  const LabelSetHeader a = test_header(3);
  LabelSetHeader b = a;
  EXPECT_FALSE(header_difference(a, b, false));
  b.labeller.options["max-iterations"] = 200;
  auto d = header_difference(a, b, false);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->field, "labeller.options.max-iterations");
  EXPECT_EQ(d->here, "100");
  EXPECT_EQ(d->there, "200");
  b = a;
  b.shard = Shard{1, 2};
  EXPECT_EQ(header_difference(a, b, false)->field, "shard");
  EXPECT_FALSE(header_difference(a, b, true));
  b.source.count = 4;
  EXPECT_EQ(header_difference(a, b, true)->field, "source.count");
}

TEST(LabelSetHeader, ParsedBackEqual) {
  LabelSetHeader h;
  h.source.kind = LabelSource::Kind::Generated;
  h.source.family = "uniform";
  h.source.users = 8;
  h.source.count = 5;
  h.source.first_seed = 41;
  h.source.vehicles = 3;
  h.source.side_km = 7.5;
  h.labeller.method = "milp";
  h.labeller.options = {{"time-limit", 2}, {"threads", 1}, {"use-all-vehicles", false}};
  h.nctd_version = "0.1.0";
  h.shard = Shard{2, 3};
  const std::string line = header_line(h);
  EXPECT_EQ(parse_header(io::parse_json_text(line)), h);
  EXPECT_EQ(header_line(parse_header(io::parse_json_text(line))), line);
}

TEST(LabelSetHeader, RouteOrderIsWrittenAndOlderSetsReadAsPlanVehicles) {
  LabelSetHeader h = test_header(3);
  h.route_order = RouteOrder::PlanVehicles;
  nlohmann::json j = io::parse_json_text(header_line(h));
  EXPECT_EQ(j["route_order"], "plan-vehicles");
  EXPECT_EQ(parse_header(j).route_order, RouteOrder::PlanVehicles);
  j["route_order"] = "first-pickup";
  EXPECT_EQ(parse_header(j).route_order, RouteOrder::FirstPickup);
  j.erase("route_order");  // a set written before the field existed
  EXPECT_EQ(parse_header(j).route_order, RouteOrder::PlanVehicles);
  j["route_order"] = "by-vehicle";
  try {
    parse_header(j);
    ADD_FAILURE() << "an unknown route order was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "route_order");
  }
}

TEST(Shard, ParsesKOfNAndRefusesTheRest) {
  EXPECT_EQ(parse_shard("2/4"), (Shard{2, 4}));
  EXPECT_TRUE((Shard{2, 4}).holds(5));
  EXPECT_FALSE((Shard{2, 4}).holds(4));
  for (const char* bad : {"3/2", "0/2", "1/0", "a/b", "1/", "/2", "12", "-1/2", "1/2/3", " 1/2"}) {
    try {
      parse_shard(bad);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(e.path(), "--shard") << bad;
    }
  }
}

}  // namespace
}  // namespace nctd::learn
