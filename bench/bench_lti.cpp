// The linear-systems core beside SLICOT, same systems, same run:
//  - frequency response: lti::frequency_response (balance + Hessenberg + per-frequency Hessenberg
//    solves) vs TB05AD (INITA = 'G' on the first frequency, then 'H'), 100 frequencies;
//  - zoh hold matrices: lti::hold_matrices (one block exponential) vs MB05ND (exp(Aδ) and its
//    integral by Padé), followed by the product with B.
// Systems: random stable, 2 inputs, 2 outputs, 10 to 100 states.
// Run:  OPENBLAS_NUM_THREADS=1 build/bin/bench_lti --benchmark_counters_tabular=true
// It ends with the table of the maglev_* and slicot_* CPU times of the same state count.
#include <benchmark/benchmark.h>

#include <complex>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "area_table.h"
#include "lti/discretize.h"
#include "lti/frequency_response.h"
#include "lti/state_space.h"

extern "C" {
void tb05ad_(const char* baleig, const char* inita, const int* n, const int* m, const int* p,
             std::complex<double>* freq, double* a, const int* lda, double* b, const int* ldb,
             double* c, const int* ldc, double* rcond, std::complex<double>* g, const int* ldg,
             double* evre, double* evim, std::complex<double>* hinvb, const int* ldhinv, int* iwork,
             double* dwork, const int* ldwork, std::complex<double>* zwork, const int* lzwork,
             int* info);
void mb05nd_(const int* n, const double* delta, const double* a, const int* lda, double* ex,
             const int* ldex, double* exint, const int* ldexin, const double* tol, int* iwork,
             double* dwork, const int* ldwork, int* info);
}

namespace {

using maglev::Matrix;
using maglev::Vector;
using maglev::lti::StateSpace;

StateSpace random_system(int n) {
  std::mt19937_64 g(static_cast<unsigned>(n));
  std::normal_distribution<double> d(0.0, 1.0);
  Matrix A(n, n), B(n, 2), C(2, n), D(2, 2);
  for (auto* M : {&A, &B, &C, &D})
    for (Eigen::Index j = 0; j < M->cols(); ++j)
      for (Eigen::Index i = 0; i < M->rows(); ++i) (*M)(i, j) = d(g);
  const double shift = Eigen::EigenSolver<Matrix>(A, false).eigenvalues().real().maxCoeff();
  A -= (shift + 0.1) * Matrix::Identity(n, n);
  return StateSpace(A, B, C, D);
}

const Vector& frequencies() {
  static const Vector w = maglev::lti::log_frequency_grid(1e-2, 1e3, 100);
  return w;
}

void maglev_freqresp(benchmark::State& state) {
  const StateSpace sys = random_system(static_cast<int>(state.range(0)));
  for (auto _ : state)
    benchmark::DoNotOptimize(maglev::lti::frequency_response(sys, frequencies()));
}

void slicot_freqresp(benchmark::State& state) {
  const StateSpace sys = random_system(static_cast<int>(state.range(0)));
  const int n = static_cast<int>(sys.nx()), m = 2, p = 2;
  const int ldwork = 4 * n + m + p + 100, lzwork = n * n + 2 * n + 10;
  std::vector<int> iwork(static_cast<std::size_t>(n));
  std::vector<double> dwork(static_cast<std::size_t>(ldwork)), evre(static_cast<std::size_t>(n)),
      evim(static_cast<std::size_t>(n));
  std::vector<std::complex<double>> zwork(static_cast<std::size_t>(lzwork)),
      hinvb(static_cast<std::size_t>(n * m));
  for (auto _ : state) {
    Matrix A = sys.A(), B = sys.B(), C = sys.C();
    std::vector<std::complex<double>> G(static_cast<std::size_t>(p * m * frequencies().size()));
    for (Eigen::Index k = 0; k < frequencies().size(); ++k) {
      std::complex<double> s(0.0, frequencies()(k));
      double rcond = 0;
      int info = 0;
      // 'A': balance A first (as maglev does); 'G' reduces A to Hessenberg once, then 'H'
      tb05ad_(k == 0 ? "A" : "N", k == 0 ? "G" : "H", &n, &m, &p, &s, A.data(), &n, B.data(), &n,
              C.data(), &p, &rcond, G.data() + k * p * m, &p, evre.data(), evim.data(),
              hinvb.data(), &n, iwork.data(), dwork.data(), &ldwork, zwork.data(), &lzwork, &info);
    }
    benchmark::DoNotOptimize(G.data());
  }
}

void maglev_zoh(benchmark::State& state) {
  const StateSpace sys = random_system(static_cast<int>(state.range(0)));
  for (auto _ : state)
    benchmark::DoNotOptimize(maglev::lti::hold_matrices(sys.A(), sys.B(), 0.01, false));
}

void slicot_zoh(benchmark::State& state) {
  const StateSpace sys = random_system(static_cast<int>(state.range(0)));
  const int n = static_cast<int>(sys.nx()), ldwork = n * (n + 1) + 10;
  const double delta = 0.01, tol = 1e-15;
  std::vector<int> iwork(static_cast<std::size_t>(n));
  std::vector<double> dwork(static_cast<std::size_t>(ldwork));
  for (auto _ : state) {
    Matrix Phi(n, n), Int(n, n);
    int info = 0;
    mb05nd_(&n, &delta, sys.A().data(), &n, Phi.data(), &n, Int.data(), &n, &tol, iwork.data(),
            dwork.data(), &ldwork, &info);
    const Matrix Gamma = Int * sys.B();
    benchmark::DoNotOptimize(Gamma.data());
  }
}

}  // namespace

BENCHMARK(maglev_freqresp)->Arg(10)->Arg(20)->Arg(50)->Arg(100)->MeasureProcessCPUTime();
BENCHMARK(slicot_freqresp)->Arg(10)->Arg(20)->Arg(50)->Arg(100)->MeasureProcessCPUTime();
BENCHMARK(maglev_zoh)->Arg(10)->Arg(20)->Arg(50)->Arg(100)->MeasureProcessCPUTime();
BENCHMARK(slicot_zoh)->Arg(10)->Arg(20)->Arg(50)->Arg(100)->MeasureProcessCPUTime();

namespace {

// CPU time per iteration (µs) of every run, by name ("maglev_zoh/50"); with
// --benchmark_repetitions the median of the repetitions.
struct Collector : benchmark::ConsoleReporter {
  std::map<std::string, double> us;
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& r : runs) {
      if (r.run_type == Run::RT_Aggregate) {
        if (r.aggregate_name == "median") us[r.run_name.str()] = cpu_us(r);
      } else if (r.repetitions <= 1) {
        us[r.benchmark_name()] = cpu_us(r);
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
  static double cpu_us(const Run& r) {
    return r.GetAdjustedCPUTime() * benchmark::GetTimeUnitMultiplier(benchmark::kMicrosecond) /
           benchmark::GetTimeUnitMultiplier(r.time_unit);
  }
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  Collector rep;
  benchmark::RunSpecifiedBenchmarks(&rep);
  maglev::bench::AreaTable table("Linear systems (frequency response at 100 frequencies; zoh)",
                                 "TB05AD, MB05ND", "µs", "Google Benchmark CPU time");
  for (const char* op : {"freqresp", "zoh"})
    for (const int n : {10, 20, 50, 100}) {
      const std::string arg = "/" + std::to_string(n) + "/process_time";
      const auto a = rep.us.find(std::string("maglev_") + op + arg);
      const auto b = rep.us.find(std::string("slicot_") + op + arg);
      if (a == rep.us.end() || b == rep.us.end()) continue;
      table.add(std::string(op) + (op[0] == 'f' ? " (TB05AD)" : " (MB05ND)"), n, a->second,
                b->second, a->second / b->second);
    }
  table.print();
  benchmark::Shutdown();
  return 0;
}
