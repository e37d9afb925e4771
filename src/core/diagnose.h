#pragma once
// Why an instance cannot be solved at all: users that no plan can serve and
// fleet-wide seat shortages, each with the numbers. A pre-flight check for
// solvers and the CLI; an empty answer does not prove feasibility.
#include <string>
#include <vector>

#include "core/instance.h"

namespace nctd {

struct Diagnosis {
  // "wheelchair_seats" / "normal_seats": no single vehicle has enough seats
  //   of the user's kind for their `seats`;
  // "too_far": even alone, picked up at the window opening, the user cannot
  //   reach the facility by arrive_by - beta;
  // "fleet_wheelchair_seats" / "fleet_normal_seats": the users of that kind
  //   need more seats than the whole fleet has (each vehicle makes one trip).
  std::string kind;
  int user = 0;         // node index, 0 for fleet-wide findings
  std::string message;  // human-readable, with the numbers
};

std::vector<Diagnosis> diagnose(const Instance& inst);

}  // namespace nctd
