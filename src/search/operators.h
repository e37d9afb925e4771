#pragma once
// Factories of the local-search operators, one per file (op_*.cpp).
#include <memory>
#include <vector>

#include "search/operator.h"

namespace nctd::search {

std::unique_ptr<Operator> make_relocate();
std::unique_ptr<Operator> make_swap();
std::unique_ptr<Operator> make_two_opt_star();
std::unique_ptr<Operator> make_or_opt();
std::unique_ptr<Operator> make_cross();
std::unique_ptr<Operator> make_route_elimination(const Neighbours& neighbours);

// The standard set, in the order local search tries them (node operators
// first, then route elimination).
std::vector<std::unique_ptr<Operator>> make_operators(const Neighbours& neighbours);

}  // namespace nctd::search
