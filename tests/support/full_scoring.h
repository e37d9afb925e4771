#pragma once
// For tests of the search layer: an operator's best variant of (u, v) scored
// in full, as the local search scored it before its pruning
// (SearchState::score with improving_only refuses moves that cannot improve,
// tested in tests/search/test_operators.cpp). Tests that apply "any valid
// move, improving or not" use this, so that they still see worsening moves.
#include "search/operator.h"

namespace nctd::testing {

inline search::Move best_in_full(search::Operator& op, const search::SearchState& s, int u, int v) {
  auto* plans = dynamic_cast<search::PlanOperator*>(&op);
  if (!plans) return op.evaluate(s, u, v);  // route elimination: scored in full already
  search::Move best;
  for (int variant = 0; variant < plans->variants(); ++variant) {
    search::Plan plan;
    if (!plans->plan(s, u, v, variant, plan)) continue;
    search::Move m = s.score(plan);
    m.u = u;
    m.v = v;
    m.variant = variant;
    if (search::better(m, best)) best = m;
  }
  return best;
}

}  // namespace nctd::testing
