#include "core/number_text.h"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <string>

namespace maglev {
namespace {

// Reference: the C library's printf (C11 7.21.6.1), the form every former copy used.
std::string printf_text(const char* format, int precision, double x) {
  char buf[512];
  std::snprintf(buf, sizeof buf, format, precision, x);
  return buf;
}

const double kValues[] = {0.0,        -0.0,       1.0,      -1.5,    0.1,     1.0 / 3.0,
                          123456.789, 1e-300,     4.9e-324, 1e308,   -2.5e-7, 9.99995,
                          1e21,       31415.9265, 7.849e3,  0.000125};

TEST(NumberText, SignificantMatchesPrintfG) {
  for (int digits : {1, 3, 4, 6, 10, 12, 17})
    for (double x : kValues) EXPECT_EQ(significant_text(x, digits), printf_text("%.*g", digits, x));
}

TEST(NumberText, SignificantMatchesAnOstreamWithThatPrecision) {
  for (int digits : {3, 6, 10, 12})
    for (double x : kValues) {
      std::ostringstream s;
      s.precision(digits);
      s << x;
      EXPECT_EQ(significant_text(x, digits), s.str());
    }
}

TEST(NumberText, FixedMatchesPrintfF) {
  for (int decimals : {0, 1, 3, 6})
    for (double x : kValues) {
      if (std::abs(x) < 1e30) {
        EXPECT_EQ(fixed_text(x, decimals), printf_text("%.*f", decimals, x));
      }
    }
}

TEST(NumberText, ShortestReadsBackExactly) {
  for (double x : kValues) {
    const std::string t = shortest_text(x);
    double back = 0.0;
    std::from_chars(t.data(), t.data() + t.size(), back);  // strtod would flag the denormal
    EXPECT_EQ(back, x) << t;
  }
  EXPECT_EQ(shortest_text(0.1), "0.1");
  EXPECT_EQ(shortest_text(1e308), "1e+308");
}

TEST(NumberText, NonFiniteValues) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(significant_text(inf, 6), "inf");
  EXPECT_EQ(significant_text(-inf, 6), "-inf");
  EXPECT_EQ(fixed_text(inf, 3), "inf");
  EXPECT_EQ(shortest_text(std::numeric_limits<double>::quiet_NaN()), "nan");
}

}  // namespace
}  // namespace maglev
