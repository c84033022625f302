// CARE and DARE: maglev (mateq::solve_care / solve_dare) beside SLICOT SB02OD (JOBB = 'B', the
// extended-pencil method of deflating subspaces) on the same plants in the same run. Plants:
// random unstable (entries N(0, 1/n), so several eigenvalues in the right half plane / outside
// the unit circle) and mass–spring chains (lightly damped, forces on the first and last mass),
// n = 4 … 60 states. Q = I, R = I. At the end a table of time ratios maglev / SB02OD and the
// agreement of the two X.
//
//   OPENBLAS_NUM_THREADS=1 build/bin/bench_riccati [--benchmark_min_time=0.2]
//
// Then a paired table (bench/paired_timing.h: alternating batches, median ratio), the figure to
// quote on a shared machine; --paired=dare (or care, or none) limits it, --max-states=N its sizes.
//
// Times are CPU times of one solve in µs (one thread: set OPENBLAS_NUM_THREADS=1 so that CPU time
// is the whole cost; both sides call the same LAPACK/BLAS).
//
// Two maglev configurations: "full" (defaults: balancing, scaling, K, closed-loop poles,
// residual and the sep-based condition estimate) and "lean" (condition estimate off; SB02OD
// returns X, the closed-loop spectrum and rcond(U11), not K, a residual or a condition number).
//
// --paired=schur adds the ordered real Schur form under the Schur routes and the H∞ γ test
// (mateq::ordered_schur) beside LAPACK's dgees + dtrsen, on each plant's CARE Hamiltonian
// [A, −BBᵀ; −Q, −Aᵀ] (order 2n), the stable eigenvalues leading.
#include <benchmark/benchmark.h>

#include <malloc.h>
#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "area_table.h"
#include "mateq/blas_threads.h"
#include "mateq/riccati.h"
#include "mateq/riccati_problem.h"
#include "mateq/schur.h"
#include "paired_timing.h"
#include "test_support/chain_plant.h"
#include "test_support/random_matrix.h"
#include "test_support/slicot_sb02od.h"

extern "C" {
void dgees_(const char* jobvs, const char* sort, int (*select)(const double*, const double*),
            const int* n, double* a, const int* lda, int* sdim, double* wr, double* wi, double* vs,
            const int* ldvs, double* work, const int* lwork, int* bwork, int* info, std::size_t,
            std::size_t);
void dtrsen_(const char* job, const char* compq, const int* select, const int* n, double* t,
             const int* ldt, double* q, const int* ldq, double* wr, double* wi, int* m, double* s,
             double* sep, double* work, const int* lwork, int* iwork, const int* liwork, int* info,
             std::size_t, std::size_t);
}

namespace {

using maglev::Matrix;

struct Plant {
  Matrix A, B, Q, R;
};

// Discrete-time by a truncated Taylor series of exp(A·h) (h small, exact enough for a plant).
Matrix expm_small(const Matrix& Ah) {
  Matrix E = Matrix::Identity(Ah.rows(), Ah.cols()), term = E;
  for (int k = 1; k < 20; ++k) {
    term = term * Ah / k;
    E += term;
  }
  return E;
}

Plant make_plant(const std::string& kind, int n, bool discrete) {
  Plant p;
  if (kind == "random") {
    const int m = std::max(1, n / 5);
    p.A = maglev::test_support::random_normal_matrix(n, n, 100 + n) / std::sqrt(double(n));
    if (discrete) p.A *= 1.1;
    p.B = maglev::test_support::random_normal_matrix(n, m, 200 + n);
  } else {  // mass–spring chain (test_support/chain_plant.h)
    const maglev::test_support::ChainPlant c = maglev::test_support::mass_spring_chain(n);
    p.A = c.A;
    p.B = c.B;
    if (discrete) {
      const double h = 0.1;
      p.B = h * p.B;  // forward-Euler input map; the plant only has to be a plant
      p.A = expm_small(h * p.A);
    }
  }
  p.Q = Matrix::Identity(n, n);
  p.R = Matrix::Identity(p.B.cols(), p.B.cols());
  return p;
}

// SB02OD with its workspace allocated once per plant (SLICOT takes it from the caller).
struct Sb02od : maglev::test_support::Sb02od {
  explicit Sb02od(const Plant& p)
      : maglev::test_support::Sb02od(int(p.A.rows()), int(p.B.cols())) {}
  int solve(const Plant& p, bool discrete) {
    return maglev::test_support::Sb02od::solve(p.A, p.B, p.Q, p.R, discrete);
  }
};

const std::vector<int> kSizes = {1, 2, 3, 4, 6, 8, 12, 16, 24, 32, 48, 60};

// The chain has n/2 masses: even orders only.
bool exists(const std::string& kind, int n) { return kind == "random" || (n >= 2 && n % 2 == 0); }
const std::vector<std::string> kKinds = {"random", "chain"};

// Rounds of the paired measurement: 31 keeps the median within a few % at load ~10 (2 cores).
constexpr int kPairedRounds = 31;

void bench_maglev(benchmark::State& st, std::string kind, int n, bool discrete, bool lean) {
  const Plant p = make_plant(kind, n, discrete);
  maglev::mateq::RiccatiOptions o;
  o.estimate_condition = !lean;
  const Matrix S(0, 0);
  for (auto _ : st) {
    auto r = discrete ? maglev::mateq::solve_dare(p.A, p.B, p.Q, p.R, S, o)
                      : maglev::mateq::solve_care(p.A, p.B, p.Q, p.R, S, o);
    if (r.status != maglev::Status::kSolved) st.SkipWithError(r.message.c_str());
    benchmark::DoNotOptimize(r.X.data());
  }
}

void bench_slicot(benchmark::State& st, std::string kind, int n, bool discrete) {
  const Plant p = make_plant(kind, n, discrete);
  Sb02od w(p);
  for (auto _ : st) {
    const int info = w.solve(p, discrete);
    if (info != 0) st.SkipWithError(("SB02OD info " + std::to_string(info)).c_str());
    benchmark::DoNotOptimize(w.x.data());
  }
}

// Collects real time per benchmark name for the ratio table.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, double> time_us;  // CPU time: the machine may be shared
  void ReportRuns(const std::vector<Run>& runs) override {
    // With --benchmark_repetitions the median of the repetitions (robust on a shared machine);
    // without, the single run.
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      if (r.run_type == Run::RT_Aggregate) {
        if (r.aggregate_name == "median") time_us[r.run_name.str()] = r.GetAdjustedCPUTime();
      } else if (r.repetitions <= 1) {
        time_us[r.benchmark_name()] = r.GetAdjustedCPUTime();
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
};

std::string name(const char* eq, const char* impl, const std::string& kind, int n) {
  return std::string(eq) + "/" + impl + "/" + kind + "/n=" + std::to_string(n);
}

}  // namespace

// The ordered Schur form of each plant's CARE Hamiltonian: mateq::ordered_schur against LAPACK's
// dgees (Schur vectors, no sorting) then dtrsen (the stable eigenvalues first, no condition
// numbers), with the workspace allocated once outside the timed calls; paired as above.
void schur_table(int max_states) {
  std::printf("\nordered Schur form of the CARE Hamiltonian (paired, median of %d rounds)\n",
              kPairedRounds);
  maglev::bench::AreaTable table(
      "ordered real Schur form of the CARE Hamiltonian (order 2n)", "dgees + dtrsen", "µs",
      "paired CPU time, median of " + std::to_string(kPairedRounds) + " alternated rounds",
      "LAPACK");
  double log_sum = 0.0;
  int count = 0;
  for (const auto& kind : kKinds)
    for (int n : kSizes) {
      if (!exists(kind, n) || n > max_states) continue;
      const Plant p = make_plant(kind, n, false);
      Matrix H(2 * n, 2 * n);
      H << p.A, -p.B * p.R.inverse() * p.B.transpose(), -p.Q, -p.A.transpose();
      const int m = 2 * n;
      Matrix T(m, m), U(m, m);
      std::vector<double> wr(m), wi(m), work(66 * m);
      std::vector<int> sel(m);
      const int lwork = static_cast<int>(work.size());
      auto mine = [&H] {
        const auto s = maglev::mateq::ordered_schur(H, maglev::mateq::TimeDomain::kContinuous);
        benchmark::DoNotOptimize(s.U.data());
      };
      auto theirs = [&] {
        T = H;
        int sdim = 0, info = 0, k = 0, liwork = 1, iwork = 0;
        double s = 0.0, sep = 0.0;
        dgees_("V", "N", nullptr, &m, T.data(), &m, &sdim, wr.data(), wi.data(), U.data(), &m,
               work.data(), &lwork, nullptr, &info, 1, 1);
        for (int j = 0; j < m; ++j) sel[j] = wr[j] < 0.0 ? 1 : 0;
        dtrsen_("N", "V", sel.data(), &m, T.data(), &m, U.data(), &m, wr.data(), wi.data(), &k,
                &s, &sep, work.data(), &lwork, &iwork, &liwork, &info, 1, 1);
        benchmark::DoNotOptimize(U.data());
      };
      const auto r = maglev::bench::paired_ratio(mine, theirs, kPairedRounds);
      std::printf("schur %-7s %4d %12.1f %12.1f %9.3f\n", kind.c_str(), n, r.a_us, r.b_us,
                  r.ratio);
      log_sum += std::log(r.ratio);
      ++count;
      table.add(kind, n, r.a_us, r.b_us, r.ratio);
    }
  if (count > 0)
    std::printf("schur paired geometric mean ordered_schur/(dgees + dtrsen): %.3f (%d)\n",
                std::exp(log_sum / count), count);
  table.print();
}

int main(int argc, char** argv) {
  // One BLAS thread for both sides (mateq/blas_threads.h: a threaded OpenBLAS spins on these
  // sizes, SLICOT's routines more than maglev's).
  maglev::mateq::use_single_threaded_blas();
  // Steady-state heap: without this glibc gives the top of the heap back to the kernel after
  // every solve (> 128 kB freed) and takes it back with page faults in the next, which measured
  // ~20 % of a 60-state DARE. SB02OD's workspace is allocated once outside the timed loop, so
  // this only removes an allocator artefact from maglev's side.
  mallopt(M_TRIM_THRESHOLD, 64 << 20);
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  for (const char* eq : {"care", "dare"}) {
    const bool discrete = std::string(eq) == "dare";
    for (const auto& kind : kKinds)
      for (int n : kSizes) {
        if (!exists(kind, n)) continue;
        benchmark::RegisterBenchmark(name(eq, "maglev_full", kind, n).c_str(), bench_maglev, kind,
                                     n, discrete, false)
            ->Unit(benchmark::kMicrosecond);
        benchmark::RegisterBenchmark(name(eq, "maglev_lean", kind, n).c_str(), bench_maglev, kind,
                                     n, discrete, true)
            ->Unit(benchmark::kMicrosecond);
        benchmark::RegisterBenchmark(name(eq, "sb02od", kind, n).c_str(), bench_slicot, kind, n,
                                     discrete)
            ->Unit(benchmark::kMicrosecond);
      }
  }
  // --paired=care,dare (default both) or --paired=none: which equations get the paired table.
  std::string paired = "care,dare";
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]).rfind("--paired=", 0) == 0) {
      paired = std::string(argv[i]).substr(9);
      for (int j = i; j + 1 < argc; ++j) argv[j] = argv[j + 1];
      --argc;
      break;
    }
  // --max-states=N: the paired table only for n ≤ N (a quick look at the small sizes).
  int max_states = 1 << 30;
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]).rfind("--max-states=", 0) == 0) {
      max_states = std::stoi(std::string(argv[i]).substr(13));
      for (int j = i; j + 1 < argc; ++j) argv[j] = argv[j + 1];
      --argc;
      break;
    }
  benchmark::Initialize(&argc, argv);
  RatioReporter rep;
  benchmark::RunSpecifiedBenchmarks(&rep);

  std::printf("\n%-5s %-7s %4s %12s %12s %12s %9s %9s %10s\n", "eq", "plant", "n", "full_us",
              "lean_us", "sb02od_us", "full/sb", "lean/sb", "|dX|/|X|");
  double log_full = 0, log_lean = 0;
  int count = 0;
  for (const char* eq : {"care", "dare"}) {
    const bool discrete = std::string(eq) == "dare";
    for (const auto& kind : kKinds)
      for (int n : kSizes) {
        if (!exists(kind, n)) continue;
        const auto f = rep.time_us.find(name(eq, "maglev_full", kind, n));
        const auto l = rep.time_us.find(name(eq, "maglev_lean", kind, n));
        const auto s = rep.time_us.find(name(eq, "sb02od", kind, n));
        if (f == rep.time_us.end() || l == rep.time_us.end() || s == rep.time_us.end()) continue;
        // Agreement of the two solutions on this plant.
        const Plant p = make_plant(kind, n, discrete);
        Sb02od w(p);
        const int info = w.solve(p, discrete);
        const auto r = discrete ? maglev::mateq::solve_dare(p.A, p.B, p.Q, p.R, Matrix(0, 0))
                                : maglev::mateq::solve_care(p.A, p.B, p.Q, p.R, Matrix(0, 0));
        const Matrix Xs = w.X();
        const double dx = info == 0 ? (r.X - Xs).norm() / Xs.norm() : NAN;
        std::printf("%-5s %-7s %4d %12.1f %12.1f %12.1f %9.3f %9.3f %10.2e\n", eq, kind.c_str(), n,
                    f->second, l->second, s->second, f->second / s->second, l->second / s->second,
                    dx);
        log_full += std::log(f->second / s->second);
        log_lean += std::log(l->second / s->second);
        ++count;
      }
  }
  if (count > 0)
    std::printf("geometric mean time ratio maglev/SB02OD: full %.3f, lean %.3f (%d plants)\n",
                std::exp(log_full / count), std::exp(log_lean / count), count);

  // Paired measurement (bench/paired_timing.h): batches of maglev and SB02OD alternated, median
  // of the per-round ratios; the robust figure on a shared machine. A filter that matches no
  // benchmark (--benchmark_filter=^$) runs only this table.
  // The tables hold the "lean" figure: the same work as SB02OD (no condition estimate).
  std::printf("\npaired (alternating batches, median of %d rounds)\n", kPairedRounds);
  std::printf("%-5s %-7s %4s %12s %12s %12s %9s %9s  %s\n", "eq", "plant", "n", "full_us",
              "lean_us", "sb02od_us", "full/sb", "lean/sb",
              "route doubling+newton unrefined_residual fallback");
  for (const char* eq : {"care", "dare"}) {
    if (paired.find(eq) == std::string::npos) continue;
    const bool discrete = std::string(eq) == "dare";
    maglev::bench::AreaTable table(
        std::string(discrete ? "DARE" : "CARE") + " (no condition estimate, as SB02OD)", "SB02OD",
        "µs", "paired CPU time, median of " + std::to_string(kPairedRounds) + " alternated rounds");
    double pf = 0, pl = 0;
    int pc = 0;
    for (const auto& kind : kKinds)
      for (int n : kSizes) {
        if (!exists(kind, n) || n > max_states) continue;
        const Plant p = make_plant(kind, n, discrete);
        Sb02od w(p);
        maglev::mateq::RiccatiOptions full, lean;
        lean.estimate_condition = false;
        const Matrix S(0, 0);
        auto mine = [&](const maglev::mateq::RiccatiOptions& o) {
          return [&p, &S, &o, discrete] {
            auto r = discrete ? maglev::mateq::solve_dare(p.A, p.B, p.Q, p.R, S, o)
                              : maglev::mateq::solve_care(p.A, p.B, p.Q, p.R, S, o);
            benchmark::DoNotOptimize(r.X.data());
          };
        };
        auto theirs = [&w, &p, discrete] {
          w.solve(p, discrete);
          benchmark::DoNotOptimize(w.x.data());
        };
        const auto rf = maglev::bench::paired_ratio(mine(full), theirs, kPairedRounds);
        const auto rl = maglev::bench::paired_ratio(mine(lean), theirs, kPairedRounds);
        // The route the lean solve takes: method, doubling steps, Newton steps, why it fell back.
        const auto route = discrete ? maglev::mateq::solve_dare(p.A, p.B, p.Q, p.R, S, lean)
                                    : maglev::mateq::solve_care(p.A, p.B, p.Q, p.R, S, lean);
        std::printf("%-5s %-7s %4d %12.1f %12.1f %12.1f %9.3f %9.3f  %s %d+%d %.1e %s\n", eq,
                    kind.c_str(), n, rf.a_us, rl.a_us, 0.5 * (rf.b_us + rl.b_us), rf.ratio,
                    rl.ratio, std::string(maglev::mateq::to_string(route.method_used)).c_str(),
                    route.doubling_steps, route.refinement_steps, route.unrefined_residual,
                    route.fallback_reason.c_str());
        pf += std::log(rf.ratio);
        pl += std::log(rl.ratio);
        ++pc;
        table.add(std::string(eq) + " " + kind, n, rl.a_us, rl.b_us, rl.ratio);
      }
    std::printf("%s paired geometric mean maglev/SB02OD: full %.3f, lean %.3f (%d plants)\n", eq,
                std::exp(pf / pc), std::exp(pl / pc), pc);
    table.print();
  }
  if (paired.find("schur") != std::string::npos) schur_table(max_states);
  benchmark::Shutdown();
  return 0;
}
