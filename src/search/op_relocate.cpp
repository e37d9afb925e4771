// Relocate: move user u next to its neighbour v (variant 0 after v, 1 before),
// within a route or into another; v = 0 moves u onto a free vehicle alone.
#include "search/operators.h"

namespace nctd::search {

namespace {

class Relocate final : public PlanOperator {
 public:
  const char* name() const override { return "relocate"; }
  bool opens_routes() const override { return true; }
  using Operator::evaluate;
  Move evaluate(const SearchState& s, const PairView& pair) override { return evaluate_variants(*this, s, pair); }

  int variants() const override { return 2; }
  bool plan(const SearchState& s, const PairView& pair, int variant, Plan& p) const override {
    const int u = pair.u, v = pair.v, a = pair.a, i = pair.i, ma = pair.ma, b = pair.b;
    if (a < 0) return false;
    if (v == 0) {  // a route of its own
      if (variant != 0 || !s.has_free_slot()) return false;
      p.from_a = a;
      p.a.piece(a, 0, i);
      p.a.piece(a, i + 1, ma);
      p.b.user(u);
      return true;
    }
    if (b < 0 || v == u) return false;
    const int t = pair.j + (variant == 0 ? 1 : 0);  // insert before this index of b
    p.from_a = a;
    if (b != a) {
      if (!s.exchange_may_seat(a, i, i + 1, b, 0, 0)) return false;
      p.from_b = b;
      p.a.piece(a, 0, i);
      p.a.piece(a, i + 1, ma);
      p.b.piece(b, 0, t);
      p.b.user(u);
      p.b.piece(b, t, pair.mb);
      return true;
    }
    if (t == i || t == i + 1) return false;  // u stays where it is
    if (t < i) {
      p.a.piece(a, 0, t);
      p.a.user(u);
      p.a.piece(a, t, i);
      p.a.piece(a, i + 1, ma);
    } else {
      p.a.piece(a, 0, i);
      p.a.piece(a, i + 1, t);
      p.a.user(u);
      p.a.piece(a, t, ma);
    }
    return true;
  }
};

}  // namespace

std::unique_ptr<Operator> make_relocate() { return std::make_unique<Relocate>(); }

}  // namespace nctd::search
