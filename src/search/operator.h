#pragma once
// The small interface every local-search operator implements (docs/ARCHITECTURE.md
// point 3, after PyVRP's LocalSearchOperator): evaluate, apply, name,
// counters. One operator per file (op_*.cpp).
//
// Most operators rewrite at most two routes as concatenations of pieces of
// the current routes and single users; they describe a move as such a Plan
// and the shared code below scores it with segments (O(1) per prefix/suffix
// piece) and applies it, so the scored and the applied sequences cannot
// differ.
#include <array>
#include <memory>
#include <vector>

#include "search/neighbours.h"
#include "search/route_plan.h"
#include "search/search_state.h"

namespace nctd::search {

// Where u and v are: what every operator and every variant of the move
// (u, v) reads first, read once per pair (the local search builds it once
// for all operators).
struct PairView {
  int u = 0, v = 0;
  int a = -1, i = -1, ma = 0;  // u's slot (-1: unassigned), its position there, the route's size
  int b = -1, j = -1, mb = 0;  // the same for v (b = -1 also for v = 0)
  static PairView of(const SearchState& s, int u, int v) {
    PairView p;
    p.u = u;
    p.v = v;
    p.a = s.slot_of(u);
    if (p.a >= 0) p.i = s.pos_of(u), p.ma = s.size(p.a);
    p.b = v > 0 ? s.slot_of(v) : -1;
    if (p.b >= 0) p.j = s.pos_of(v), p.mb = s.size(p.b);
    return p;
  }
};

class Operator {
 public:
  struct Counters {
    long evaluated = 0;  // moves scored
    long applied = 0;    // moves applied
  };

  virtual ~Operator() = default;
  virtual const char* name() const = 0;
  // The best variant of the move defined by user u and its neighbour v (v = 0:
  // "onto a free vehicle", where opens_routes()); invalid when no variant is
  // feasible or, for plan operators, none can improve (SearchState::score's
  // bound: the local search takes improving moves only). Route operators
  // (per_route()) act on u's route and ignore v.
  virtual Move evaluate(const SearchState& s, const PairView& pair) = 0;
  Move evaluate(const SearchState& s, int u, int v) { return evaluate(s, PairView::of(s, u, v)); }
  // Applies a move that evaluate returned on the unchanged state.
  virtual void apply(SearchState& s, const Move& m) = 0;
  virtual bool opens_routes() const { return false; }
  virtual bool per_route() const { return false; }

  Counters counters;
};

// Operators whose moves are Plans: variants 0..variants()-1 of each (u, v).
class PlanOperator : public Operator {
 public:
  using Operator::evaluate;
  Move evaluate(const SearchState& s, const PairView& pair) override { return evaluate_variants(*this, s, pair); }
  void apply(SearchState& s, const Move& m) override;

  virtual int variants() const = 0;
  // Fills plan for the variant of the pair; false when the variant does not apply.
  virtual bool plan(const SearchState& s, const PairView& pair, int variant, Plan& out) const = 0;
  bool plan(const SearchState& s, int u, int v, int variant, Plan& out) const {
    return plan(s, PairView::of(s, u, v), variant, out);
  }

 protected:
  // The best variant of (u, v). Op is the operator's final class, so that
  // its evaluate() can call this with *this and the calls of variants() and
  // plan(), the innermost loop of the local search, are direct (and inlined)
  // rather than virtual.
  template <class Op>
  Move evaluate_variants(const Op& op, const SearchState& s, const PairView& pair) {
    Move best;
    Plan plan_buf;
    const int variant_count = op.variants();
    for (int variant = 0; variant < variant_count; ++variant) {
      plan_buf.a.count = plan_buf.b.count = 0;  // parts past count are never read
      plan_buf.from_a = plan_buf.from_b = -1;
      if (op.plan(s, pair, variant, plan_buf)) consider(s, pair, variant, plan_buf, best);
    }
    return best;
  }
  // Scores a planned variant of the pair and keeps it in best when better.
  void consider(const SearchState& s, const PairView& pair, int variant, const Plan& plan, Move& best) {
    ++counters.evaluated;
    Move m = s.score(plan, true);  // the local search takes improving moves only
    m.u = pair.u;
    m.v = pair.v;
    m.variant = variant;
    if (better(m, best)) best = m;
  }
};

}  // namespace nctd::search
