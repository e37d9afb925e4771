#pragma once
// The one way from a spec to an Instance for every caller (CLI, generators,
// tests): validate the spec, have the chosen provider compute the travel
// matrix once, and build the Instance around it. Copies of the Instance share
// nothing with the provider afterwards; they copy the finished numbers.
#include <optional>
#include <string>

#include "core/instance.h"
#include "core/travel_matrix.h"

namespace nctd::io {

struct TravelOptions {
  // Road-network times (io/travel_table.h) replacing the SPEC §1 default
  // provider, the file's travel_minutes included; N+1 nodes in the spec's order.
  std::optional<TravelMatrix> table;
  // Crow-flies correction for lat/lng and x/y times (io/travel_providers.h);
  // must stay 1 with a table or with the file's travel_minutes.
  double detour = 1;
};

// validate_spec first, so every rule of the file is reported with its JSON
// path before any provider runs; then the table, or default_travel_matrix
// (SPEC §1 precedence), and the Instance. InputError "travel table" when the
// table's size does not fit the spec, "detour" for a factor that is bad or
// does not apply.
Instance build_instance(InstanceSpec spec, TravelOptions options = {});

// An importer's day name, from --name (`given`) or else the file's name: InputError naming --name or the
// file when it is not UTF-8 (a Shift-JIS file name from a Japanese Windows share, for instance).
void require_utf8_name(const std::string& name, const std::string& given, const std::string& file);

}  // namespace nctd::io
