#pragma once
// The day's problem (SPEC §1), immutable and validated on construction
// (docs/ARCHITECTURE.md point 1). Node 0 is the facility, nodes 1..N the users in
// listed order; vehicles are 0..K-1 in listed order.
//
// An Instance is built from (InstanceSpec, TravelMatrix): the spec is the day
// file as read or generated, the matrix the finished travel times a provider
// computed (io/travel_providers.h; io::build_instance picks the SPEC §1
// default). The spec does not carry the finished matrix because its
// travel_minutes is the file's own optional content: it round-trips through
// instance_to_json unchanged, so a computed geodesic matrix or a road table
// never becomes part of a written day file, and a table can replace the
// file's times without editing the spec.
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/params.h"
#include "core/travel_matrix.h"

namespace nctd {

enum class CoordKind { None, LatLng, Planar };

// SPEC §8: a morning pick-up day (homes -> facility, the paper's problem) or
// an afternoon drop-off day (facility -> homes), docs/DROPOFF.md.
enum class Direction { Pickup, Dropoff };

// A location: (lat, lng) in degrees for LatLng, (x, y) in km for Planar.
struct Point {
  double a = 0;  // lat or x
  double b = 0;  // lng or y
  bool operator==(const Point&) const = default;
};

// Raw description of an instance as a reader or generator produces it, before
// validation. Field names follow SPEC §7; every time is in minutes.
// On a drop-off day `pickup` holds the requested drop-off time (the file's
// "dropoff": home arrival), `window` the home arrival window, and
// depart_after replaces arrive_by (the file has no arrive_by then).
struct UserSpec {
  std::string id;
  std::string name;               // optional, may be empty
  std::optional<Point> location;  // absent only when travel_minutes is given
  std::optional<double> pickup;   // TS; may be omitted when window is given
  double arrive_by = 0;           // TG (pick-up days)
  double depart_after = 0;        // drop-off days: ready to leave the facility
  double task = 0;
  bool wheelchair = false;
  std::optional<std::pair<double, double>> window;  // overrides TS ± alpha
  int seats = 1;                                    // seats of the user's kind taken (companions)
  std::string notes;               // free text for the dispatcher and drivers (nctd import); travels to every output
  std::optional<double> max_ride;  // SPEC §8: this user's ride limit (replaces params.max_ride)
  std::string vehicle;             // SPEC §8 Locks: the vehicle that must serve this user ("": any)
  // docs/PROBLEM.md §7 "extra": text the day carries for people (a roster's columns nctd does not interpret:
  // address, phone, ...), by column name; shown by the reports, ignored by the evaluator and every solver.
  std::map<std::string, std::string> extra{};
  bool operator==(const UserSpec&) const = default;
};

struct VehicleSpec {
  std::string id;
  int wheelchair_seats = 0;
  int normal_seats = 0;
  // docs/PROBLEM.md, shifts: the vehicle leaves the facility no earlier than available_from and is back by
  // available_until (minutes; absent: no bound).
  std::optional<double> available_from = std::nullopt, available_until = std::nullopt;
  std::string driver{};                        // the driver's name, for the driver sheet ("": not given)
  std::map<std::string, std::string> extra{};  // as UserSpec::extra: a fleet's columns nctd does not interpret
  bool operator==(const VehicleSpec&) const = default;
};

// A vehicle's shift on the pick-up form (docs/PROBLEM.md): leave the facility at `start` or later, be back by
// `end`. Without one, the whole day.
struct VehicleShift {
  double start = -std::numeric_limits<double>::infinity();
  double end = std::numeric_limits<double>::infinity();
  bool operator==(const VehicleShift&) const = default;
};

struct InstanceSpec {
  std::string name;
  std::string date{};  // the calendar day as YYYY-MM-DD (nctd import --date), "" when not known; for people only
  Direction direction = Direction::Pickup;
  CoordKind coords = CoordKind::None;
  std::optional<Point> facility;
  std::vector<UserSpec> users;
  std::vector<VehicleSpec> vehicles;
  std::vector<std::pair<std::string, std::string>> incompatible;
  Params params;
  // The file's explicit matrix (SPEC §1 precedence 1), as written; the
  // Instance reads travel times only from its TravelMatrix.
  std::optional<std::vector<std::vector<double>>> travel_minutes;
  bool operator==(const InstanceSpec&) const = default;
};

// Checks every rule of SPEC §7 on the spec alone, the file's travel_minutes
// included; throws InputError naming the JSON path (e.g. "users[3].arrive_by",
// "travel_minutes[2][3]") of the first broken rule. Providers may rely on a
// spec that passed: locations present and in range, matrix well formed. A
// day is valid on its own or not at all: a road table given elsewhere
// replaces its times but does not excuse missing locations.
void validate_spec(const InstanceSpec& spec);

class Instance {
 public:
  // Validates spec (validate_spec) and that travel_times has N+1 nodes,
  // stores travel_times as they are (never recomputed, also not on copy), and
  // precomputes windows, the visiting restriction and incompatibilities.
  // Throws InputError naming the JSON path of the first broken rule.
  Instance(InstanceSpec spec, TravelMatrix travel_times);

  const InstanceSpec& spec() const { return spec_; }
  const std::string& name() const { return spec_.name; }
  const Params& params() const { return spec_.params; }
  CoordKind coords() const { return spec_.coords; }

  int num_users() const { return n_; }
  int num_nodes() const { return n_ + 1; }
  int num_vehicles() const { return static_cast<int>(spec_.vehicles.size()); }

  // Travel time in minutes between nodes (0 = facility).
  double travel(int from, int to) const { return travel_(static_cast<size_t>(from), static_cast<size_t>(to)); }
  const TravelMatrix& travel_matrix() const { return travel_; }
  // Where travel(from, to) is stored (for hot loops that prefetch it).
  const double* travel_address(int from, int to) const {
    return travel_.address(static_cast<size_t>(from), static_cast<size_t>(to));
  }

  // Per user i in 1..N.
  const UserSpec& user(int i) const { return spec_.users[i - 1]; }
  const std::string& user_id(int i) const { return spec_.users[i - 1].id; }
  double earliest(int i) const { return earliest_[i]; }
  double latest(int i) const { return latest_[i]; }
  double requested(int i) const { return requested_[i]; }                 // TS (window midpoint if no pickup)
  double arrive_by(int i) const { return spec_.users[i - 1].arrive_by; }  // TG
  double task(int i) const { return task_[i]; }
  bool wheelchair(int i) const { return spec_.users[i - 1].wheelchair; }
  int seats(int i) const { return spec_.users[i - 1].seats; }
  double depart_after(int i) const { return spec_.users[i - 1].depart_after; }  // drop-off days
  // SPEC §8: user i's ride limit in minutes (+inf: none), and whether any user has one.
  double max_ride(int i) const { return max_ride_[i]; }
  bool has_ride_limits() const { return has_ride_limits_; }
  // SPEC §8 Locks: the vehicle index that must serve user i (-1: any), and whether any user has one.
  int fixed_vehicle(int i) const { return fixed_vehicle_[i]; }
  bool has_fixed_vehicles() const { return has_fixed_vehicles_; }

  // Visiting restriction (SPEC §2): whether user j may directly follow user i.
  // Arcs from and to the facility are always allowed.
  bool arc_allowed(int from, int to) const { return arc_allowed_[static_cast<size_t>(from) * (n_ + 1) + to] != 0; }
  bool incompatible(int i, int j) const { return incompatible_[static_cast<size_t>(i) * (n_ + 1) + j] != 0; }
  const std::vector<int>& incompatible_with(int i) const { return incompatible_list_[i]; }

  // Per vehicle k in 0..K-1.
  const VehicleSpec& vehicle(int k) const { return spec_.vehicles[k]; }
  const std::string& vehicle_id(int k) const { return spec_.vehicles[k].id; }
  int wheelchair_seats(int k) const { return spec_.vehicles[k].wheelchair_seats; }
  int normal_seats(int k) const { return spec_.vehicles[k].normal_seats; }
  // Vehicle k's shift (the whole day without one; kNoVehicle: none), and whether any vehicle has one.
  const VehicleShift& shift(int k) const { return k >= 0 ? shift_[static_cast<size_t>(k)] : kWholeDay; }
  bool has_shifts() const { return has_shifts_; }
  // docs/PROBLEM.md "Multi-trip": trips a vehicle may make (params.max_trips) and the turnaround between them.
  int max_trips() const { return spec_.params.max_trips; }
  bool multi_trip() const { return spec_.params.max_trips > 1; }
  double turnaround() const { return spec_.params.turnaround; }

  std::optional<int> find_user(const std::string& id) const;     // node index
  std::optional<int> find_vehicle(const std::string& id) const;  // vehicle index

  // Earliest window opening over all users (the paper's operation start, t=0
  // for the MILP) and the latest arrive_by (end of the horizon).
  double day_start() const { return day_start_; }
  double day_end() const { return day_end_; }

  // Drop-off days (docs/DROPOFF.md): every solver and the segment fold work on
  // the pick-up form, the day mirrored in time (route order reversed, a stop
  // time d read as mirror_origin - d - task). pickup_form() is that day (this
  // one itself on a pick-up day); core/dropoff.h maps plans both ways.
  Direction direction() const { return spec_.direction; }
  bool is_dropoff() const { return spec_.direction == Direction::Dropoff; }
  const Instance& pickup_form() const { return pickup_form_ ? *pickup_form_ : *this; }
  double mirror_origin() const { return mirror_origin_; }
  // Throws InternalError naming `who` on a drop-off day: for code that reads
  // the pick-up rules directly (the segment fold of a sequence, the search's
  // segment model, the MILP). The day's own arc_allowed() and arrive_by() are
  // the pick-up rules' and mean nothing on a drop-off day.
  void require_pickup_form(const char* who) const;

 private:
  InstanceSpec spec_;
  int n_ = 0;
  TravelMatrix travel_;
  std::vector<double> earliest_, latest_, requested_, task_, max_ride_;
  std::vector<int> fixed_vehicle_;
  std::vector<VehicleShift> shift_;
  static constexpr VehicleShift kWholeDay{};
  bool has_ride_limits_ = false, has_fixed_vehicles_ = false, has_shifts_ = false;
  std::shared_ptr<const Instance> pickup_form_;  // drop-off days only
  double mirror_origin_ = 0;
  std::vector<uint8_t> arc_allowed_, incompatible_;
  std::vector<std::vector<int>> incompatible_list_;
  std::unordered_map<std::string, int> user_index_, vehicle_index_;
  double day_start_ = 0, day_end_ = 0;
};

}  // namespace nctd
