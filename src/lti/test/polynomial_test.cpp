// Polynomial arithmetic, the Routh–Hurwitz test and roots (lti/transfer_function.h).
#include <gtest/gtest.h>

#include <cmath>

#include "lti/transfer_function.h"

namespace maglev::lti {
namespace {

Polynomial p(std::initializer_list<double> c) {
  Polynomial v(static_cast<Eigen::Index>(c.size()));
  Eigen::Index k = 0;
  for (double x : c) v(k++) = x;
  return v;
}

TEST(Polynomial, ProductAndSum) {
  // (x + 1)(x² − 2x + 3) = x³ − x² + x + 3.
  EXPECT_EQ(multiply_polynomials(p({1, 1}), p({1, -2, 3})), p({1, -1, 1, 3}));
  // Aligned at the constant term: (x² + 2x + 3) + (4x + 5) = x² + 6x + 8.
  EXPECT_EQ(add_polynomials(p({1, 2, 3}), p({4, 5})), p({1, 6, 8}));
  EXPECT_EQ(add_polynomials(p({4, 5}), p({1, 2, 3})), p({1, 6, 8}));
  EXPECT_EQ(multiply_polynomials(Polynomial(), p({1, 2})), p({0}));
}

TEST(Polynomial, RouthHurwitzOnKnownCases) {
  EXPECT_TRUE(is_hurwitz(p({1, 3, 3, 1})));    // (s+1)³
  EXPECT_FALSE(is_hurwitz(p({1, 0, 1})));      // ±j: boundary is not strictly stable
  EXPECT_FALSE(is_hurwitz(p({1, 1, 1, 1})));   // (s+1)(s²+1)
  EXPECT_FALSE(is_hurwitz(p({1, -1, 2})));     // right half-plane pair
  EXPECT_FALSE(is_hurwitz(p({1, 2, 3, 10})));  // all positive, a1a2 < a3: unstable pair
  EXPECT_TRUE(is_hurwitz(p({1, 2, 3, 5.9})));  // a1a2 > a3
  EXPECT_FALSE(is_hurwitz(p({1, 2, 1, 0})));   // a root at 0
  EXPECT_TRUE(is_hurwitz(p({-2, -6, -4})));    // sign of the leading coefficient
  EXPECT_FALSE(is_hurwitz(p({1, NAN, 1})));
  EXPECT_TRUE(is_hurwitz(p({0, 0, 1, 1})));  // leading zeros are not roots
  // Badly scaled: (s + 1e-3)(s + 1)(s + 1e4)(s + 1e7), roots over ten decades.
  const Polynomial wide = multiply_polynomials(multiply_polynomials(p({1, 1e-3}), p({1, 1})),
                                               multiply_polynomials(p({1, 1e4}), p({1, 1e7})));
  EXPECT_TRUE(is_hurwitz(wide));
  EXPECT_FALSE(is_hurwitz(multiply_polynomials(wide, p({1, -1e2}))));
  // The roots of the wide one, each to its own relative rounding (the scaled companion matrix).
  const ComplexVector roots = polynomial_roots(wide);
  ASSERT_EQ(roots.size(), 4);
  for (double r : {1e-3, 1.0, 1e4, 1e7}) {
    double best = 1e300;
    for (const Complex& z : roots) best = std::min(best, std::abs(z + r) / r);
    EXPECT_LT(best, 1e-9) << r;
  }
}

TEST(Polynomial, RootsAtTheOriginAreExact) {
  // x²(x − 2): two exact zeros, then 2.
  const ComplexVector r = polynomial_roots(p({1, -2, 0, 0}));
  ASSERT_EQ(r.size(), 3);
  EXPECT_EQ(r(0), Complex(0.0, 0.0));
  EXPECT_EQ(r(1), Complex(0.0, 0.0));
  EXPECT_NEAR(std::abs(r(2) - 2.0), 0.0, 1e-15);
  EXPECT_EQ(polynomial_roots(p({3})).size(), 0);
}

}  // namespace
}  // namespace maglev::lti
