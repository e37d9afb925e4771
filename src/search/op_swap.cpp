// Swap: exchange the positions of user u and its neighbour v (same route or two).
#include "search/operators.h"

namespace nctd::search {

namespace {

class Swap final : public PlanOperator {
 public:
  const char* name() const override { return "swap"; }
  using Operator::evaluate;
  Move evaluate(const SearchState& s, const PairView& pair) override { return evaluate_variants(*this, s, pair); }

  int variants() const override { return 1; }
  bool plan(const SearchState& s, const PairView& pair, int, Plan& p) const override {
    const int u = pair.u, v = pair.v, a = pair.a, b = pair.b, i = pair.i, j = pair.j;
    if (a < 0 || b < 0 || u == v) return false;
    p.from_a = a;
    if (a != b) {
      if (!s.exchange_may_seat(a, i, i + 1, b, j, j + 1)) return false;
      p.from_b = b;
      p.a.piece(a, 0, i);
      p.a.user(v);
      p.a.piece(a, i + 1, pair.ma);
      p.b.piece(b, 0, j);
      p.b.user(u);
      p.b.piece(b, j + 1, pair.mb);
      return true;
    }
    const int lo = std::min(i, j), hi = std::max(i, j);
    const auto& users = s.users(a);
    p.a.piece(a, 0, lo);
    p.a.user(users[hi]);
    p.a.piece(a, lo + 1, hi);
    p.a.user(users[lo]);
    p.a.piece(a, hi + 1, pair.ma);
    return true;
  }
};

}  // namespace

std::unique_ptr<Operator> make_swap() { return std::make_unique<Swap>(); }

}  // namespace nctd::search
