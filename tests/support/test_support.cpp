#include "support/test_support.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "io/build_instance.h"

namespace nctd::testing {

InstanceSpec worked_example_spec() {
  InstanceSpec s;
  s.name = "worked-example";
  auto user = [](std::string id, double pickup, double task, bool wheel) {
    UserSpec u;
    u.id = std::move(id);
    u.pickup = pickup;
    u.arrive_by = 540;
    u.task = task;
    u.wheelchair = wheel;
    return u;
  };
  s.users = {user("a", 480, 2, false), user("b", 490, 3, true), user("c", 485, 2, false), user("d", 520, 1, false)};
  s.vehicles = {{"v1", 1, 2}, {"v2", 0, 3}, {"v3", 0, 2}};
  s.travel_minutes = std::vector<std::vector<double>>{
      {0, 5, 8, 6, 10}, {5, 0, 4, 9, 12}, {8, 4, 0, 7, 6}, {6, 9, 7, 0, 5}, {10, 12, 6, 5, 0}};
  return s;
}

Instance worked_example() { return io::build_instance(worked_example_spec()); }

InstanceSpec dropoff_example_spec() {
  InstanceSpec s;
  s.name = "dropoff-example";
  s.direction = Direction::Dropoff;
  auto user = [](std::string id, double dropoff, double task, bool wheel, double depart_after) {
    UserSpec u;
    u.id = std::move(id);
    u.pickup = dropoff;
    u.task = task;
    u.wheelchair = wheel;
    u.depart_after = depart_after;
    return u;
  };
  s.users = {user("a", 850, 2, false, 830), user("b", 880, 3, true, 835), user("c", 845, 2, false, 820)};
  s.vehicles = {{"v1", 1, 2}, {"v2", 0, 3}};
  s.travel_minutes = std::vector<std::vector<double>>{{0, 5, 8, 6}, {5, 0, 4, 9}, {8, 4, 0, 7}, {6, 9, 7, 0}};
  return s;
}

InstanceSpec planar_spec(std::vector<Point> homes) {
  InstanceSpec s;
  s.name = "planar";
  s.coords = CoordKind::Planar;
  s.facility = Point{0, 0};
  for (size_t i = 0; i < homes.size(); ++i) {
    UserSpec u;
    u.id = "u" + std::to_string(i + 1);
    u.location = homes[i];
    u.pickup = 480;
    u.arrive_by = 560;
    s.users.push_back(u);
  }
  s.vehicles = {{"car", 1, 4}};
  return s;
}

InstanceSpec random_instance_spec(uint64_t seed, const RandomInstanceOptions& opt) {
  Rng rng(seed);
  auto coord = [&] { return rng.uniform_real(0, opt.side_km); };
  auto when = [&] { return rng.uniform_real(480, 480 + opt.horizon); };
  auto unit = [&] { return rng.uniform01(); };
  InstanceSpec s;
  s.name = "random-" + std::to_string(seed);
  s.coords = CoordKind::Planar;
  s.facility = Point{opt.side_km / 2, opt.side_km / 2};
  for (int i = 0; i < opt.users; ++i) {
    UserSpec u;
    u.id = "u" + std::to_string(i + 1);
    u.location = Point{coord(), coord()};
    u.pickup = std::round(when());
    u.arrive_by = *u.pickup + 40 + std::round(unit() * 40);
    u.task = rng.uniform_int(0, 5);
    u.wheelchair = unit() < opt.wheelchair_share;
    s.users.push_back(std::move(u));
  }
  for (int k = 0; k < opt.vehicles; ++k)
    s.vehicles.push_back({"car" + std::to_string(k + 1), rng.uniform_int(0, opt.max_wheelchair_seats),
                          rng.uniform_int(1, opt.max_normal_seats)});
  for (int p = 0; p < opt.incompatible_pairs && opt.users > 1; ++p) {
    const int a = rng.uniform_int(0, opt.users - 1), b = rng.uniform_int(0, opt.users - 1);
    if (a != b) s.incompatible.emplace_back(s.users[a].id, s.users[b].id);
  }
  return s;
}

Solution random_solution(const Instance& inst, Rng& rng) {
  std::vector<int> users(inst.num_users());
  for (int i = 0; i < inst.num_users(); ++i) users[i] = i + 1;
  rng.shuffle(users);
  Solution sol;
  const int k = inst.num_vehicles();
  for (int v = 0; v < k; ++v) sol.routes.push_back({v, {}});
  for (int u : users) sol.routes[rng.uniform_int(0, k - 1)].users.push_back(u);
  return sol;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

std::string without_runtimes(const std::string& text) {
  static const std::string key = "\"runtime_ms\":";
  std::string out;
  size_t at = 0;
  for (size_t hit; (hit = text.find(key, at)) != std::string::npos;) {
    out.append(text, at, hit - at).append(key).append("0");
    at = hit + key.size();
    while (at < text.size() && std::string_view("-0123456789.eE+").find(text[at]) != std::string_view::npos) ++at;
  }
  return out.append(text, at, std::string::npos);
}

}  // namespace nctd::testing
