// Cross exchange: swap the string of 1..3 users starting at u with the string
// of 1..3 users starting at its neighbour v in another route (lengths (1,1)
// are left to swap). Variant = 3 * (la - 1) + (lb - 1).
#include "search/operators.h"

namespace nctd::search {

namespace {

class Cross final : public PlanOperator {
 public:
  const char* name() const override { return "cross"; }
  using Operator::evaluate;
  // evaluate_variants, with the seat filter of all nine variants at once.
  Move evaluate(const SearchState& s, const PairView& pair) override {
    Move best;
    if (pair.a < 0 || pair.b < 0 || pair.a == pair.b) return best;
    unsigned seated = s.string_exchanges_may_seat(pair.a, pair.i, pair.b, pair.j) & ~1u;  // (1, 1) is swap's
    Plan p;
    while (seated != 0) {
      const int variant = __builtin_ctz(seated);
      seated &= seated - 1;
      p.a.count = p.b.count = 0;
      build(pair, 1 + variant / 3, 1 + variant % 3, p);
      consider(s, pair, variant, p, best);
    }
    return best;
  }

  int variants() const override { return 9; }
  bool plan(const SearchState& s, const PairView& pair, int variant, Plan& p) const override {
    const int la = 1 + variant / 3, lb = 1 + variant % 3;
    if (la == 1 && lb == 1) return false;
    const int a = pair.a, b = pair.b, i = pair.i, j = pair.j, ma = pair.ma, mb = pair.mb;
    if (a < 0 || b < 0 || a == b) return false;
    if (i + la > ma || j + lb > mb) return false;
    if (!s.exchange_may_seat(a, i, i + la, b, j, j + lb)) return false;
    build(pair, la, lb, p);
    return true;
  }

 private:
  static void build(const PairView& pair, int la, int lb, Plan& p) {
    const int a = pair.a, b = pair.b, i = pair.i, j = pair.j, ma = pair.ma, mb = pair.mb;
    p.from_a = a;
    p.from_b = b;
    p.a.piece(a, 0, i);
    p.a.piece(b, j, j + lb);
    p.a.piece(a, i + la, ma);
    p.b.piece(b, 0, j);
    p.b.piece(a, i, i + la);
    p.b.piece(b, j + lb, mb);
  }
};

}  // namespace

std::unique_ptr<Operator> make_cross() { return std::make_unique<Cross>(); }

}  // namespace nctd::search
