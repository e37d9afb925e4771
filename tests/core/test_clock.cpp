// Progress lines' durations (core/clock.h), by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/clock.h"

namespace nctd {
namespace {

TEST(FormatDuration, SecondsMinutesAndHours) {
  EXPECT_EQ(format_duration(0), "0s");
  EXPECT_EQ(format_duration(12.4), "12s");
  EXPECT_EQ(format_duration(59.6), "1m00s");
  EXPECT_EQ(format_duration(185), "3m05s");
  EXPECT_EQ(format_duration(3600), "1h00m");
  EXPECT_EQ(format_duration(3725), "1h02m");
}

TEST(FormatDuration, UnknownIsAQuestionMark) {
  EXPECT_EQ(format_duration(-1), "?");
  EXPECT_EQ(format_duration(std::numeric_limits<double>::infinity()), "?");
  EXPECT_EQ(format_duration(std::nan("")), "?");
}

TEST(FormatClock, RoundTripsHoursAndMinutes) {
  EXPECT_EQ(format_clock(8 * 60 + 5), "08:05");
  EXPECT_EQ(parse_clock("08:05"), 485.0);
  EXPECT_FALSE(parse_clock("8h05").has_value());
}

}  // namespace
}  // namespace nctd
