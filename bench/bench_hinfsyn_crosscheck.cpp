// Cross-check of maglev's optimal γ against SLICOT (issue 3, "Done when"): on generated plants
// (bench/hinf_bench_plants.h: mass–spring chains up to 60 states, random stable and unstable
// plants with D11, D22 ≠ 0 and unnormalised D12/D21, mixed-sensitivity designs), a careful
// bisection on log γ whose feasibility test is SB10FD at fixed γ AND an independent closed-loop
// check (lti::lft, poles stable, norms::hinf_norm ≤ γ) — SB10FD's own success is not trusted
// (COMPleib EB2). Prints both optima; exits 1 if any pair differs by more than 1e-4 relative.
#include <cmath>
#include <cstdio>
#include <string>

#include "hinf_bench_plants.h"
#include "core/errors.h"
#include "lti/interconnect.h"
#include "norms/hinf_norm.h"
#include "slicot_hinf.h"
#include "synthesis/hinf_synthesis.h"

namespace {

using namespace maglev;

constexpr double kAgreement = 1e-4;     // the bar
constexpr double kBisectionTol = 1e-6;  // the SLICOT bisection is run 100× tighter

bool slicot_feasible(const synthesis::GeneralizedPlant& P, double gamma, bench::SlicotWork& w) {
  const bench::SlicotController k = bench::sb10fd(P, gamma, w);
  if (k.info != 0) return false;
  const lti::StateSpace K(k.Ak, k.Bk, k.Ck, k.Dk);
  lti::StateSpace T;
  try {
    T = lti::lft(P.system(), K, P.ny(), P.nu());
  } catch (const InvalidInput&) {
    return false;
  }
  if (T.nx() > 0 &&
      Eigen::EigenSolver<Matrix>(T.A(), false).eigenvalues().real().maxCoeff() >= 0.0)
    return false;
  norms::HinfNormOptions o;
  o.tol = 1e-8;
  return norms::hinf_norm(T, o).norm <= gamma;
}

}  // namespace

int main() {
  auto plants = bench::benchmark_plants();
  plants.push_back(bench::mass_spring_chain(25));        // 50 states
  plants.push_back(bench::random_plant(20, 1.0, 21));     // strongly unstable
  plants.push_back(bench::mixed_sensitivity_chain(10));  // 21
  int failures = 0;
  std::printf("%-14s %6s %16s %16s %10s\n", "plant", "states", "gamma maglev", "gamma SB10FD+chk",
              "rel diff");
  for (const auto& p : plants) {
    const synthesis::HinfResult r = synthesis::hinf_synthesis(p.plant);
    if (r.status != Status::kSolved) {
      std::printf("%-14s maglev failed: %s\n", p.name.c_str(), r.message.c_str());
      ++failures;
      continue;
    }
    bench::SlicotWork w;
    double lo = r.gamma * 0.5, hi = r.gamma * 2.0;
    while (slicot_feasible(p.plant, lo, w) && lo > 1e-12) lo *= 0.5;
    while (!slicot_feasible(p.plant, hi, w) && hi < 1e12) hi *= 2.0;
    while (std::log(hi / lo) > kBisectionTol) {
      const double mid = std::sqrt(lo * hi);
      (slicot_feasible(p.plant, mid, w) ? hi : lo) = mid;
    }
    const double diff = std::abs(r.gamma - hi) / hi;
    const bool ok = diff <= kAgreement;
    failures += ok ? 0 : 1;
    std::printf("%-14s %6ld %16.10g %16.10g %10.2e %s\n", p.name.c_str(),
                static_cast<long>(p.plant.nx()), r.gamma, hi, diff, ok ? "ok" : "DIFFERS");
  }
  std::printf("%d disagreement(s)\n", failures);
  return failures == 0 ? 0 : 1;
}
