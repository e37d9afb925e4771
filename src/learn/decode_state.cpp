#include "learn/decode_state.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/errors.h"
#include "core/route_rules.h"

namespace nctd::learn {

DecodeState::DecodeState(const Instance& inst)
    : inst_(&inst),
      visited_(inst.num_nodes(), 0),
      allowed_(inst.num_nodes(), 0),
      on_board_(inst),
      users_left_(inst.num_users()) {
  if (inst.num_vehicles() < 1) throw InputError("vehicles", "decoding needs at least one vehicle");
  finished_ = users_left_ == 0;
  open_route();
}

int DecodeState::vehicle() const { return route_index_ % inst_->num_vehicles(); }

void DecodeState::open_route() {
  open_ = RouteSegment{};
  open_users_.clear();
  last_ = 0;
  on_board_.clear();
  refresh_mask();
}

bool DecodeState::fits_open_route(int user) const {
  if (visited_[user] || on_board_.blocked(user)) return false;
  RouteSegment next = open_;
  append_user(*inst_, next, user);
  return seats_fit(*inst_, next.seats, vehicle()) && route_timing(*inst_, next).timing_feasible;
}

void DecodeState::refresh_mask() {
  std::fill(allowed_.begin(), allowed_.end(), 0);
  any_user_allowed_ = false;
  if (finished_) return;
  for (int u = 1; u <= inst_->num_users(); ++u)
    if (fits_open_route(u)) allowed_[u] = 1, any_user_allowed_ = true;
  // The facility closes a route with users; an empty route only when no
  // user fits its vehicle (see the header).
  allowed_[0] = !open_users_.empty() || !any_user_allowed_;
}

void DecodeState::step(int node) {
  if (node < 0 || node >= inst_->num_nodes() || !allowed_[node])
    throw InternalError("decode: node " + std::to_string(node) + " is not allowed at step " +
                        std::to_string(sequence_.size()));
  sequence_.push_back(node);
  if (node == 0) {
    if (open_users_.empty()) {
      ++empty_routes_in_a_row_;
    } else {
      empty_routes_in_a_row_ = 0;
      closed_.push_back({route_index_ < inst_->num_vehicles() ? route_index_ : kNoVehicle, open_users_});
    }
    ++route_index_;
    // Done when every user is routed, or when a whole round of the fleet
    // found no vehicle for any user left.
    finished_ = users_left_ == 0 || empty_routes_in_a_row_ >= inst_->num_vehicles();
    open_route();
    return;
  }
  append_user(*inst_, open_, node);
  open_users_.push_back(node);
  visited_[node] = 1;
  --users_left_;
  on_board_.add(node);
  last_ = node;
  refresh_mask();
}

Solution DecodeState::plan() const {
  Solution s;
  s.routes = closed_;
  if (!open_users_.empty())
    s.routes.push_back({route_index_ < inst_->num_vehicles() ? route_index_ : kNoVehicle, open_users_});
  return s;
}

namespace {
// Taken over available seats of one kind; a kind the vehicle lacks counts as full.
double share(int64_t taken, int seats) { return seats > 0 ? double(taken) / seats : 1.0; }
}  // namespace

double DecodeState::wheelchair_share() const {
  return share(open_.seats.wheelchair, inst_->wheelchair_seats(vehicle()));
}
double DecodeState::normal_share() const { return share(open_.seats.normal, inst_->normal_seats(vehicle())); }

double DecodeState::current_time() const {
  if (open_.empty()) return inst_->day_start();
  // The kernel's earliest end of the last task, less that task: the forward
  // pass's pickup of the last user (paper eq. curtime).
  return open_.earliest_start + open_.duration - inst_->task(open_.last);
}

double DecodeState::deadline() const {
  return open_.empty() ? std::numeric_limits<double>::infinity() : open_.min_arrive_by - inst_->params().beta;
}

double DecodeState::vehicles_left_share() const {
  const int nv = inst_->num_vehicles();
  return double(std::max(0, nv - route_index_)) / nv;
}

double DecodeState::vehicle_sufficiency() const {
  const int nv = inst_->num_vehicles(), nu = inst_->num_users();
  const int rem_v = std::max(0, nv - route_index_);
  if (rem_v == 0) return -1;
  if (nu == 0) return std::tanh(1.0);
  return std::tanh(1.0 - double(users_left_) * nv / (double(rem_v) * nu));
}

void DecodeState::follow(int node, size_t position) {
  const std::string where = "sequence[" + std::to_string(position) + "]";
  const Instance& inst = *inst_;
  if (finished()) throw InputError(where, "decoding finished already (every route is closed)");
  if (node < 0 || node > inst.num_users())
    throw InputError(where, "node " + std::to_string(node) + " is not 0 (the facility) or a user 1.." +
                                std::to_string(inst.num_users()));
  if (!allowed()[node]) {
    std::string why;
    if (node == 0) {
      why = "the facility right after leaving it (an empty route) while a user fits the vehicle";
    } else if (std::find(sequence().begin(), sequence().end(), node) != sequence().end()) {
      why = "user " + inst.user_id(node) + " was picked up already";
    } else {
      why = "user " + inst.user_id(node) + " breaks a route rule on route " + std::to_string(route_index() + 1) +
            " (vehicle " + inst.vehicle_id(vehicle()) +
            "): seats, an incompatible pair, the window, an arrival deadline or the visiting restriction";
    }
    throw InputError(where, "not allowed here: " + why);
  }
  step(node);
}

Solution decode_sequence(const Instance& inst, const std::vector<int>& sequence) {
  DecodeState state(inst);
  for (size_t p = 0; p < sequence.size(); ++p) state.follow(sequence[p], p);
  if (!state.finished()) throw InputError("sequence", "ends before decoding does (the last route is not closed)");
  return state.plan();
}

}  // namespace nctd::learn
