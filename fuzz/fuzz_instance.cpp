// libFuzzer target: the instance reader, from bytes to a built Instance, as
// `nctd check` runs it (parse_json_text, parse_instance, build_instance,
// diagnose). An InputError is the one expected way to refuse an input;
// anything else (another exception, a crash, a sanitizer report, a timeout)
// is a finding. An accepted day must also survive the written form:
// parse_instance(instance_to_json(spec)) == spec (io/instance_json.h), through
// the JSON text as a file would carry it; and a plan the cheapest insertion
// builds for it (what `nctd generate` takes as its proof of feasibility) must
// be feasible by the evaluator, the single source of truth.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/diagnose.h"
#include "core/errors.h"
#include "core/evaluator.h"
#include "io/build_instance.h"
#include "io/instance_json.h"
#include "io/json_text.h"
#include "search/insertion.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const nctd::InstanceSpec spec = nctd::io::parse_instance(nctd::io::parse_json_text(text));
    const nctd::Instance inst = nctd::io::build_instance(spec);
    nctd::diagnose(inst);
    const std::string written = nctd::io::instance_to_json(spec).dump(2);
    if (!(nctd::io::parse_instance(nctd::io::parse_json_text(written)) == spec)) std::abort();  // round trip broken
    if (const auto plan = nctd::search::construct_cheapest_insertion(inst);
        plan && !nctd::evaluate(inst, *plan).feasible)
      std::abort();  // the heuristic and the evaluator disagree on feasibility
  } catch (const nctd::InputError&) {
  }
  return 0;
}
