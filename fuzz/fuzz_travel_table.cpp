// libFuzzer target: the road-network table readers (io/travel_table.h), the
// CSV one hand-written. Each input goes to both parsers, as a file of either
// format could be given to --travel-table, and to the id-keyed CSV reader for
// a three-node day (facility, a, b). An InputError is the one expected
// way to refuse a table; anything else is a finding. A table either parser
// accepts is a valid TravelMatrix (its constructor checks every cell).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/errors.h"
#include "io/travel_table.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    nctd::io::parse_csv_table(text);
  } catch (const nctd::InputError&) {
  }
  try {
    const nctd::TravelMatrix m = nctd::io::parse_csv_table_for(text, {"facility", "a", "b"});
    if (m.nodes() != 3) std::abort();  // the day's size, whatever layout the table has
  } catch (const nctd::InputError&) {
  }
  try {
    nctd::io::parse_osrm_table(text);
  } catch (const nctd::InputError&) {
  }
  return 0;
}
