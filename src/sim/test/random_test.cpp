#include "sim/random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sim/simulated_manipulator.h"

namespace maglev::sim {
namespace {

// Moments of 10^6 deviates: mean 0, variance 1, skewness 0, kurtosis 3. Tolerances ≈ 5 standard
// errors: se(mean) = 1e-3, se(var) = √2·1e-3, se(skew) = √6·1e-3, se(kurt) = √24·1e-3.
TEST(RandomStream, NormalMomentsAreStandard) {
  RandomStream g(12345);
  const int n = 1000000;
  double m1 = 0, m2 = 0, m3 = 0, m4 = 0;
  for (int k = 0; k < n; ++k) {
    const double x = g.normal();
    m1 += x;
    m2 += x * x;
    m3 += x * x * x;
    m4 += x * x * x * x;
  }
  m1 /= n, m2 /= n, m3 /= n, m4 /= n;
  EXPECT_NEAR(m1, 0.0, 5e-3);
  EXPECT_NEAR(m2, 1.0, 7e-3);
  EXPECT_NEAR(m3, 0.0, 1.3e-2);
  EXPECT_NEAR(m4, 3.0, 2.5e-2);
}

// The distribution function at a few points (including the tail beyond r = 3.44) against
// Φ(x) = ½ erfc(−x/√2); binomial standard error √(p(1−p)/n) ≤ 5e-4 at n = 10^6, tolerance 3e-3
// (≥ 6 se).
TEST(RandomStream, NormalDistributionFunction) {
  RandomStream g(99);
  const int n = 1000000;
  const double pts[] = {-3.6, -2.0, -1.0, -0.3, 0.0, 0.5, 1.5, 2.5, 3.6};
  int below[9] = {};
  for (int k = 0; k < n; ++k) {
    const double x = g.normal();
    for (int j = 0; j < 9; ++j) below[j] += x < pts[j];
  }
  for (int j = 0; j < 9; ++j) {
    const double expect = 0.5 * std::erfc(-pts[j] / std::sqrt(2.0));
    EXPECT_NEAR(static_cast<double>(below[j]) / n, expect, 3e-3) << "x = " << pts[j];
  }
}

TEST(RandomStream, SameSeedSameStream) {
  RandomStream a(7), b(7), c(8);
  for (int k = 0; k < 1000; ++k) {
    const double x = a.normal();
    EXPECT_EQ(x, b.normal());
    if (k == 0) {
      EXPECT_NE(x, c.normal());
    }
  }
  EXPECT_NE(derive_seed(1, 2), derive_seed(1, 3));
  EXPECT_NE(derive_seed(1, 2), derive_seed(2, 2));
}

}  // namespace
}  // namespace maglev::sim

namespace maglev::sim {
namespace {

// The ADC's rounding must be bitwise std::nearbyint (ties to even, signed zeros) over the codes
// of a 32-bit converter: exact halves, their neighbours one ulp away, and random values.
TEST(AdcRounding, IsBitwiseNearbyint) {
  std::vector<double> xs = {0.0,  -0.0, 0.3,  -0.3,    0.5,      -0.5,         1.5,
                            -1.5, 2.5,  -2.5, 32767.5, -32768.5, 2147483647.5, -2147483648.0};
  for (double h : {0.5, 1.5, 2.5, 1000.5, 32767.5}) {
    xs.push_back(std::nextafter(h, 0.0));
    xs.push_back(std::nextafter(h, 1e9));
    xs.push_back(-std::nextafter(h, 0.0));
  }
  RandomStream g(5);
  for (int k = 0; k < 100000; ++k) xs.push_back(g.uniform_pm1() * std::ldexp(1.0, k % 32));
  for (double x : xs) {
    const double want = std::nearbyint(x), got = round_half_even(x);
    ASSERT_EQ(std::signbit(got), std::signbit(want)) << x;
    ASSERT_EQ(got, want) << x;
  }
}

}  // namespace
}  // namespace maglev::sim
