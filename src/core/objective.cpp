#include "core/objective.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>

#include "core/errors.h"
#include "core/fmt_detail.h"
#include "core/instance.h"
#include "core/limits.h"

namespace nctd {

namespace {

bool valid_weight(double v) { return std::isfinite(v) && v >= 0 && v <= limits::kMaxWeight; }

void require_weight(double v, const char* name) {
  if (!valid_weight(v))
    throw InputError(
        std::string("weights.") + name,
        "must be a finite number in " + limits::range_text(0, limits::kMaxWeight) + ", got " + detail::fmtnum(v));
}

}  // namespace

Objective::Objective(const Weights& w) : w_(w) {
  require_weight(w.travel, "travel");
  require_weight(w.stay, "stay");
  require_weight(w.mean, "mean");
  require_weight(w.max, "max");
  require_weight(w.deviation, "deviation");
  require_weight(w.vehicle, "vehicle");
}

Weights Objective::weights_of(const Params& p) {
  return {p.w_travel, p.w_stay, p.w_mean, p.w_max, p.w_dev, p.aggregate, p.vehicle_cost};
}

Objective Objective::of(const Instance& inst) { return Objective(weights_of(inst.params())); }

Weights parse_weights(std::string_view text, const Weights& base, const std::string& option) {
  Weights w = base;
  if (text.empty())
    throw InputError(option,
                     "expected name=value pairs (travel, stay, mean, max, deviation, vehicle, objective), got nothing");
  size_t start = 0;
  std::string seen;  // names given so far: a repeated one is an error, not "last wins"
  while (start <= text.size()) {
    const size_t comma = std::min(text.find(',', start), text.size());
    const std::string_view item = text.substr(start, comma - start);
    const size_t eq = item.find('=');
    if (eq == std::string_view::npos)
      throw InputError(option, "expected name=value, got \"" + std::string(item) + "\"");
    const std::string name(item.substr(0, eq)), value(item.substr(eq + 1));
    if (name == "objective") {  // the aggregate, by name
      if (seen.find(",objective,") != std::string::npos) throw InputError(option, "objective is given twice");
      seen += ",objective,";
      if (value != "mean-max" && value != "total")
        throw InputError(option, "objective must be mean-max or total, got \"" + value + "\"");
      w.aggregate = value == "total" ? Aggregate::Total : Aggregate::MeanMax;
      start = comma + 1;
      continue;
    }
    double* slot = name == "travel"      ? &w.travel
                   : name == "stay"      ? &w.stay
                   : name == "mean"      ? &w.mean
                   : name == "max"       ? &w.max
                   : name == "deviation" ? &w.deviation
                   : name == "vehicle"   ? &w.vehicle
                                         : nullptr;
    if (!slot)
      throw InputError(option,
                       "unknown weight \"" + name + "\" (travel, stay, mean, max, deviation, vehicle, objective)");
    if (seen.find("," + name + ",") != std::string::npos)
      throw InputError(option, "weight " + name + " is given twice");
    seen += "," + name + ",";
    char* end = nullptr;
    errno = 0;
    const double v = value.empty() ? NAN : std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0' || errno == ERANGE || !valid_weight(v))
      throw InputError(option, "weight " + name + " must be a finite number in " +
                                   limits::range_text(0, limits::kMaxWeight) + ", got \"" + value + "\"");
    *slot = v;
    start = comma + 1;
  }
  // Nothing to minimise otherwise: every plan would cost 0.
  if ((w.travel == 0 && w.stay == 0) || (w.aggregate == Aggregate::MeanMax && w.mean == 0 && w.max == 0))
    throw InputError(option, "travel or stay, and mean or max, need a positive weight (got " + format_weights(w) + ")");
  return w;
}

std::string format_weights(const Weights& w) {
  // Shortest text that reads back as the same double.
  auto text = [](double v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
  };
  // deviation only when priced: the paper's weights print as they always did.
  return "travel=" + text(w.travel) + ",stay=" + text(w.stay) + ",mean=" + text(w.mean) + ",max=" + text(w.max) +
         (w.deviation > 0 ? ",deviation=" + text(w.deviation) : "") +
         (w.vehicle > 0 ? ",vehicle=" + text(w.vehicle) : "") +
         (w.aggregate == Aggregate::Total ? ",objective=total" : "");
}

}  // namespace nctd
