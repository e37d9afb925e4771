#include "io/build_instance.h"

#include "core/errors.h"
#include "core/utf8.h"
#include "io/travel_providers.h"

namespace nctd::io {

namespace {

TravelMatrix chosen_matrix(const InstanceSpec& spec, TravelOptions& options) {
  validate_spec(spec);  // linear in the spec's size; providers then need no checks of their own
  check_detour(options.detour, "detour");
  if (!options.table) return default_travel_matrix(spec, options.detour);
  if (options.detour != 1)
    throw InputError("detour", "does not apply to a road-network table (its times already follow the roads)");
  const size_t nodes = spec.users.size() + 1;
  if (options.table->nodes() != nodes)
    throw InputError("travel table", "has " + std::to_string(options.table->nodes()) + " nodes, expected " +
                                         std::to_string(nodes) + " (the facility, then " + std::to_string(nodes - 1) +
                                         " users in listed order)");
  return std::move(*options.table);
}

}  // namespace

void require_utf8_name(const std::string& name, const std::string& given, const std::string& file) {
  if (!invalid_utf8_offset(name)) return;
  if (!given.empty()) throw InputError("--name", "\"" + printable_utf8(given) + "\" is not UTF-8");
  throw InputError(printable_utf8(file), "the file's name is not UTF-8, and the day is named after it; give --name");
}

Instance build_instance(InstanceSpec spec, TravelOptions options) {
  TravelMatrix travel = chosen_matrix(spec, options);
  return Instance(std::move(spec), std::move(travel));
}

}  // namespace nctd::io
