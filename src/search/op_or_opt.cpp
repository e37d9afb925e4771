// Or-opt: move the string of 2 or 3 consecutive users starting at u next to
// its neighbour v (after or before), within a route or into another; v = 0
// puts the string on a free vehicle. Variant = 2 * (length - 2) + (0 after, 1 before).
#include "search/operators.h"

namespace nctd::search {

namespace {

class OrOpt final : public PlanOperator {
 public:
  const char* name() const override { return "or-opt"; }
  bool opens_routes() const override { return true; }
  using Operator::evaluate;
  Move evaluate(const SearchState& s, const PairView& pair) override { return evaluate_variants(*this, s, pair); }

  int variants() const override { return 4; }
  bool plan(const SearchState& s, const PairView& pair, int variant, Plan& p) const override {
    const int v = pair.v, a = pair.a, i = pair.i, ma = pair.ma, b = pair.b;
    if (a < 0) return false;
    const int len = 2 + variant / 2, after = variant % 2 == 0;
    if (i + len > ma) return false;
    p.from_a = a;
    if (v == 0) {
      if (!after || !s.has_free_slot() || len == ma) return false;
      p.a.piece(a, 0, i);
      p.a.piece(a, i + len, ma);
      p.b.piece(a, i, i + len);
      return true;
    }
    if (b < 0) return false;
    const int t = pair.j + (after ? 1 : 0);  // insert before this index of b
    if (b != a) {
      if (!s.exchange_may_seat(a, i, i + len, b, 0, 0)) return false;
      p.from_b = b;
      p.a.piece(a, 0, i);
      p.a.piece(a, i + len, ma);
      p.b.piece(b, 0, t);
      p.b.piece(a, i, i + len);
      p.b.piece(b, t, pair.mb);
      return true;
    }
    if (t >= i && t <= i + len) return false;  // v inside the string, or no change
    if (t < i) {
      p.a.piece(a, 0, t);
      p.a.piece(a, i, i + len);
      p.a.piece(a, t, i);
      p.a.piece(a, i + len, ma);
    } else {
      p.a.piece(a, 0, i);
      p.a.piece(a, i + len, t);
      p.a.piece(a, i, i + len);
      p.a.piece(a, t, ma);
    }
    return true;
  }
};

}  // namespace

std::unique_ptr<Operator> make_or_opt() { return std::make_unique<OrOpt>(); }

}  // namespace nctd::search
