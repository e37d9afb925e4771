// Asking OSRM for road times (service/osrm_client.h, issue 34), against a
// small fake OSRM on loopback: the request path holds the day's points in
// order (longitude first), seconds become minutes, and every failure is
// named (--osrm): an HTTP error with OSRM's message, a code other than "Ok",
// a null cell, a wrong size, no server, a planar day.
#include <gtest/gtest.h>
#include <httplib.h>

#include <cmath>
#include <sstream>
#include <thread>

#include "core/errors.h"
#include "io/instance_json.h"
#include "io/json_text.h"
#include "io/travel_table.h"
#include "service/osrm_client.h"
#include "support/expect_error.h"

namespace nctd {
namespace {

InstanceSpec lat_lng_day() {
  return io::parse_instance(io::parse_json_text(R"({"format": "nctd-instance/1", "name": "osrm",
    "facility": {"lat": 36.39, "lng": 139.06},
    "users": [{"id": "a", "lat": 36.40, "lng": 139.07, "pickup": "08:30", "arrive_by": "09:30", "task": 1},
              {"id": "b", "lat": 36.38, "lng": 139.05, "pickup": "08:40", "arrive_by": "09:30", "task": 1}],
    "vehicles": [{"id": "car1", "wheelchair_seats": 1, "normal_seats": 3}]})"));
}

// A fake OSRM: /osrm/table/v1/driving/<points> answers durations 60 * (i + 1) * |i - j| seconds for the points
// it was sent, or what `reply` says.
class FakeOsrm {
 public:
  FakeOsrm() {
    server_.Get(R"(/osrm/table/v1/([a-z]+)/(.*))", [this](const httplib::Request& req, httplib::Response& res) {
      last_path_ = req.path;
      last_profile_ = req.matches[1];
      if (!reply_.empty()) {
        res.status = status_;
        res.set_content(reply_, "application/json");
        return;
      }
      std::vector<std::string> points;
      std::stringstream in(std::string(req.matches[2]));
      for (std::string p; std::getline(in, p, ';');) points.push_back(p);
      std::string body = R"({"code": "Ok", "durations": [)";
      for (size_t i = 0; i < points.size(); ++i) {
        body += i ? ",[" : "[";
        for (size_t j = 0; j < points.size(); ++j)
          body += (j ? "," : "") + std::to_string(60.0 * double(i + 1) * std::fabs(double(i) - double(j)));
        body += "]";
      }
      res.set_content(body + "]}", "application/json");
    });
    port_ = server_.bind_to_any_port("127.0.0.1");
    thread_ = std::thread([this] { server_.listen_after_bind(); });
  }
  ~FakeOsrm() {
    server_.stop();
    thread_.join();
  }
  std::string url() const { return "http://127.0.0.1:" + std::to_string(port_) + "/osrm/"; }
  void reply(int status, std::string body) {
    status_ = status;
    reply_ = std::move(body);
  }
  std::string last_path_, last_profile_;

 private:
  httplib::Server server_;
  int port_ = 0;
  std::thread thread_;
  int status_ = 200;
  std::string reply_;
};

TEST(OsrmClient, AsksForTheDaysPointsInOrderAndGivesMinutes) {
  FakeOsrm osrm;
  const InstanceSpec day = lat_lng_day();
  service::OsrmRequest req;
  req.url = osrm.url();
  const TravelMatrix m = service::osrm_travel_matrix(day, req);
  EXPECT_EQ(osrm.last_path_,
            "/osrm/table/v1/driving/139.0600000,36.3900000;139.0700000,36.4000000;139.0500000,36.3800000");
  EXPECT_EQ(osrm.last_profile_, "driving");
  ASSERT_EQ(m.nodes(), 3u);
  EXPECT_DOUBLE_EQ(m(0, 1), 1.0);  // 60 s
  EXPECT_DOUBLE_EQ(m(1, 0), 2.0);  // 120 s
  EXPECT_DOUBLE_EQ(m(2, 0), 6.0);  // 3 * 2 * 60 s
  // Written keyed by id, it reads back exactly, also in another order of the day's users.
  const std::string csv = io::travel_table_csv(io::table_node_ids(day), m);
  EXPECT_EQ(io::parse_csv_table_for(csv, io::table_node_ids(day)), m);
  InstanceSpec swapped = day;
  std::swap(swapped.users[0], swapped.users[1]);
  const TravelMatrix s = io::parse_csv_table_for(csv, io::table_node_ids(swapped));
  EXPECT_DOUBLE_EQ(s(1, 0), m(2, 0));  // b is node 1 now
  EXPECT_DOUBLE_EQ(s(2, 1), m(1, 2));
}

TEST(OsrmClient, FailuresAreNamed) {
  FakeOsrm osrm;
  service::OsrmRequest req;
  req.url = osrm.url();
  const InstanceSpec day = lat_lng_day();
  osrm.reply(400, R"({"code": "InvalidQuery", "message": "Query string malformed close to position 42"})");
  testing::expect_input_error([&] { service::osrm_travel_matrix(day, req); }, "--osrm",
                              "answered HTTP 400: Query string malformed close to position 42");
  osrm.reply(200, R"({"code": "NoTable", "message": "no table"})");
  testing::expect_input_error([&] { service::osrm_travel_matrix(day, req); }, "--osrm", "not \"Ok\"");
  osrm.reply(200, R"({"code": "Ok", "durations": [[0, null, 1], [1, 0, 1], [1, 1, 0]]})");
  testing::expect_input_error([&] { service::osrm_travel_matrix(day, req); }, "--osrm", "durations[0][1]");
  osrm.reply(200, R"({"code": "Ok", "durations": [[0, 1], [1, 0]]})");
  testing::expect_input_error([&] { service::osrm_travel_matrix(day, req); }, "--osrm", "the day has 3 nodes");
  req.url = "http://127.0.0.1:1";  // nothing listens there
  req.timeout_s = 2;
  testing::expect_input_error([&] { service::osrm_travel_matrix(day, req); }, "--osrm", "no answer");
  InstanceSpec planar = day;
  planar.coords = CoordKind::Planar;
  testing::expect_input_error([&] { service::osrm_travel_matrix(planar, req); }, "--osrm", "lat/lng");
}

}  // namespace
}  // namespace nctd
