// SeatKinds, the packed seat kinds the search compares: hand cases at the
// edges of each kind, then sums, differences and the fit test against
// SeatCount and seats_fit on random loads up to the largest sums the packing
// promises.
#include <gtest/gtest.h>

#include <cstdint>

#include "core/rng.h"
#include "core/route_rules.h"

namespace nctd {
namespace {

SeatCount kinds(int64_t wheelchair, int64_t normal) {
  SeatCount s;
  s.wheelchair = wheelchair;
  s.normal = normal;
  return s;
}

TEST(SeatKinds, HandCases) {
  const SeatKinds cap = SeatKinds::of(kinds(2, 5));
  EXPECT_EQ(cap.wheelchair(), 2);
  EXPECT_EQ(cap.normal(), 5);
  EXPECT_TRUE(SeatKinds::of(kinds(0, 0)).fits(cap));
  EXPECT_TRUE(SeatKinds::of(kinds(2, 5)).fits(cap));   // exactly full
  EXPECT_FALSE(SeatKinds::of(kinds(3, 0)).fits(cap));  // one wheelchair seat short
  EXPECT_FALSE(SeatKinds::of(kinds(0, 6)).fits(cap));  // one normal seat short
  EXPECT_FALSE(SeatKinds::of(kinds(3, 6)).fits(cap));
  // A kind over its capacity is not hidden by room in the other kind.
  EXPECT_FALSE(SeatKinds::of(kinds(1, 6)).fits(SeatKinds::of(kinds(9, 5))));
  EXPECT_FALSE(SeatKinds::of(kinds(3, 1)).fits(SeatKinds::of(kinds(2, 9))));
  // No capacity at all.
  EXPECT_TRUE(SeatKinds::of(kinds(0, 0)).fits(SeatKinds{}));
  EXPECT_FALSE(SeatKinds::of(kinds(0, 1)).fits(SeatKinds{}));
  EXPECT_FALSE(SeatKinds::of(kinds(1, 0)).fits(SeatKinds{}));
}

TEST(SeatKinds, LargestKindsStayExact) {
  const int64_t top = (int64_t{1} << 31) - 1;
  const SeatKinds big = SeatKinds::of(kinds(top, top));
  EXPECT_EQ(big.wheelchair(), top);
  EXPECT_EQ(big.normal(), top);
  EXPECT_TRUE(big.fits(big));
  EXPECT_FALSE(big.fits(SeatKinds::of(kinds(top, top - 1))));
  EXPECT_FALSE(big.fits(SeatKinds::of(kinds(top - 1, top))));
  EXPECT_TRUE(SeatKinds::of(kinds(0, top)).fits(SeatKinds::of(kinds(0, top))));
}

// Random loads built as the search builds them (sums of users, differences of
// prefixes) agree with SeatCount's sums and with seats_fit.
TEST(SeatKindsProperty, SumsDifferencesAndFitsAgreeWithSeatCount) {
  Rng rng(20261223);
  int fitted = 0, refused = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const int users = rng.uniform_int(0, 40);
    SeatCount total;
    SeatKinds packed;
    SeatCount prefix;
    SeatKinds packed_prefix;
    const int cut = rng.uniform_int(0, users);
    for (int u = 0; u < users; ++u) {
      const SeatCount one =
          rng.bernoulli(0.3) ? kinds(rng.uniform_int(1, kMaxSeats), 0) : kinds(0, rng.uniform_int(1, kMaxSeats));
      total += one;
      packed += SeatKinds::of(one);
      if (u < cut) {
        prefix += one;
        packed_prefix += SeatKinds::of(one);
      }
    }
    ASSERT_EQ(packed, SeatKinds::of(total));
    const SeatKinds rest = packed - packed_prefix;  // a suffix, as the search's prefix arrays give it
    ASSERT_EQ(rest.wheelchair(), total.wheelchair - prefix.wheelchair);
    ASSERT_EQ(rest.normal(), total.normal - prefix.normal);
    const int64_t scale = int64_t{kMaxSeats} * rng.uniform_int(0, 40);
    const SeatCount cap = kinds(rng.uniform_int(0, static_cast<int>(scale / 2 + 1)) * 2,
                                rng.uniform_int(0, static_cast<int>(scale / 2 + 1)) * 2);
    const bool expected = seats_fit(total, cap);
    ASSERT_EQ(packed.fits(SeatKinds::of(cap)), expected) << "trial " << trial;
    (expected ? fitted : refused) += 1;
  }
  EXPECT_GT(fitted, 1000);
  EXPECT_GT(refused, 1000);
}

}  // namespace
}  // namespace nctd
