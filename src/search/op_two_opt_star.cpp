// 2-opt*: exchange the tails of two routes so that u and its neighbour v
// become consecutive: variant 0 joins ...u with v..., variant 1 joins ...v
// with u.... With u last and v first this merges two routes into one.
#include "search/operators.h"

namespace nctd::search {

namespace {

class TwoOptStar final : public PlanOperator {
 public:
  const char* name() const override { return "2-opt*"; }
  using Operator::evaluate;
  Move evaluate(const SearchState& s, const PairView& pair) override { return evaluate_variants(*this, s, pair); }

  int variants() const override { return 2; }
  bool plan(const SearchState& s, const PairView& pair, int variant, Plan& p) const override {
    const int a = pair.a, b = pair.b, i = pair.i, j = pair.j, ma = pair.ma, mb = pair.mb;
    if (a < 0 || b < 0 || a == b) return false;
    // The seats each route gives up: its tail (variant 0) or its head (1).
    const bool seated =
        variant == 0 ? s.exchange_may_seat(a, i + 1, ma, b, j, mb) : s.exchange_may_seat(a, 0, i, b, 0, j + 1);
    if (!seated) return false;
    p.from_a = a;
    p.from_b = b;
    if (variant == 0) {
      p.a.piece(a, 0, i + 1);
      p.a.piece(b, j, mb);
      p.b.piece(b, 0, j);
      p.b.piece(a, i + 1, ma);
    } else {
      p.a.piece(b, 0, j + 1);
      p.a.piece(a, i, ma);
      p.b.piece(a, 0, i);
      p.b.piece(b, j + 1, mb);
    }
    return true;
  }
};

}  // namespace

std::unique_ptr<Operator> make_two_opt_star() { return std::make_unique<TwoOptStar>(); }

}  // namespace nctd::search
