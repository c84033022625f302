#pragma once
/// @file Real polynomials in s as coefficient vectors, highest power first (the convention of
/// transfer functions in PAPER.md eq. 16 and of Octave's `tf`), and the strict Hurwitz test by
/// the Routh array. Used for closed-loop characteristic polynomials of single-axis loops, where
/// stability must be decided exactly at a boundary (the admissible K_a·K_s).
#include <complex>
#include <vector>

namespace maglev::manipulator {

/// c[0] sⁿ + c[1] sⁿ⁻¹ + … + c[n].
using Polynomial = std::vector<double>;

Polynomial poly_multiply(const Polynomial& a, const Polynomial& b);
/// a + b (aligned at the constant term).
Polynomial poly_add(const Polynomial& a, const Polynomial& b);
Polynomial poly_scale(const Polynomial& a, double k);
/// Value at a complex point (Horner).
std::complex<double> poly_eval(const Polynomial& p, std::complex<double> s);
/// Removes leading zero coefficients (an all-zero polynomial becomes {0}).
Polynomial poly_trim(const Polynomial& p);

/// Strict Hurwitz test: every root in Re s < 0. Routh–Hurwitz criterion (Routh 1877; e.g.
/// Franklin, Powell & Emami-Naeini, "Feedback Control of Dynamic Systems", §3.6): with the
/// leading coefficient made positive, all roots are in the open left half-plane iff every entry
/// of the first column of the Routh array is positive. A zero entry (a root on the imaginary
/// axis or a symmetric pair) is "not strictly stable", which is exactly the boundary case.
/// The variable is scaled, s = ω₀σ with ω₀ = |c[n]/c[0]|^(1/n), so that the array of
/// polynomials whose roots span many decades stays balanced. Non-finite coefficients: false.
bool is_hurwitz(const Polynomial& p);

/// Roots by the eigenvalues of the (balanced) companion matrix; for reporting and tests.
std::vector<std::complex<double>> poly_roots(const Polynomial& p);

}  // namespace maglev::manipulator
