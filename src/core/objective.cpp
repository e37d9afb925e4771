#include "core/objective.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "core/errors.h"
#include "core/fmt_detail.h"
#include "core/instance.h"
#include "core/limits.h"
#include "core/param_fields.h"

namespace nctd {

Objective::Objective(const Weights& w) : w_(w) { validate_weights(w); }

Weights Objective::weights_of(const Params& p) { return p.weights; }

Objective Objective::of(const Instance& inst) { return Objective(weights_of(inst.params())); }

Weights parse_weights(std::string_view text, const Weights& base, const std::string& option) {
  Weights w = base;
  const std::string names = weight_names();
  if (text.empty()) throw InputError(option, "expected name=value pairs (" + names + "), got nothing");
  size_t start = 0;
  std::vector<std::string> seen;  // names given so far: a repeated one is an error, not "last wins"
  while (start <= text.size()) {
    const size_t comma = std::min(text.find(',', start), text.size());
    const std::string_view item = text.substr(start, comma - start);
    start = comma + 1;
    const size_t eq = item.find('=');
    if (eq == std::string_view::npos)
      throw InputError(option, "expected name=value, got \"" + std::string(item) + "\"");
    const std::string name(item.substr(0, eq)), value(item.substr(eq + 1));
    if (std::find(seen.begin(), seen.end(), name) != seen.end())
      throw InputError(option, (name == kAggregateKey ? "" : "weight ") + name + " is given twice");
    seen.push_back(name);
    if (name == kAggregateKey) {
      const std::optional<Aggregate> a = aggregate_named(value);
      if (!a) throw InputError(option, "objective must be mean-max or total, got \"" + value + "\"");
      w.aggregate = *a;
      continue;
    }
    const auto field = std::find_if(std::begin(kWeightFields), std::end(kWeightFields),
                                    [&](const WeightField& f) { return f.name == name; });
    if (field == std::end(kWeightFields)) throw InputError(option, "unknown weight \"" + name + "\" (" + names + ")");
    char* end = nullptr;
    errno = 0;
    const double v = value.empty() ? NAN : std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v) || v < 0 || v > limits::kMaxWeight)
      throw InputError(option, "weight " + name + " must be a finite number in " +
                                   limits::range_text(0, limits::kMaxWeight) + ", got \"" + value + "\"");
    w.*field->member = v;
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
  // Weights not always written only when priced: the paper's weights print as they always did.
  std::string out;
  for (const WeightField& f : kWeightFields)
    if (f.always_written || w.*f.member > 0)
      out += (out.empty() ? "" : ",") + std::string(f.name) + "=" + text(w.*f.member);
  if (w.aggregate != Aggregate::MeanMax)
    out += "," + std::string(kAggregateKey) + "=" + std::string(aggregate_name(w.aggregate));
  return out;
}

}  // namespace nctd
