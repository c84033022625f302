#pragma once
// Paired timing of two implementations of the same computation, for ratios that survive a
// shared, loaded machine: batches of the two are alternated (A, B, A, B, ...) and timed with the
// thread's CPU clock, so both see the same cache and frequency conditions within a round; the
// reported ratio is the median over rounds of time(A)/time(B) per call. Google Benchmark's
// separate runs of A and B can be seconds apart and differ by ±30 % under load (measured on the
// 2-core CI machine with three builds running); the paired median moved by a few % there.
#include <time.h>

#include <algorithm>
#include <vector>

namespace maglev::bench {

struct PairedRatio {
  double a_us = 0.0;   ///< median CPU time of one call of A, µs
  double b_us = 0.0;   ///< median CPU time of one call of B, µs
  double ratio = 0.0;  ///< median over rounds of (A per call)/(B per call)
};

inline double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Calls per batch so that a batch of `f` takes about `batch_seconds` of CPU.
template <class F>
int calls_per_batch(F& f, double batch_seconds) {
  const double t0 = thread_cpu_seconds();
  f();
  const double one = std::max(thread_cpu_seconds() - t0, 1e-7);
  return std::clamp(static_cast<int>(batch_seconds / one), 1, 100000);
}

template <class A, class B>
PairedRatio paired_ratio(A a, B b, int rounds = 15, double batch_seconds = 2e-3) {
  a();  // warm-up: first-touch allocations, lazily bound symbols
  b();
  const int ka = calls_per_batch(a, batch_seconds), kb = calls_per_batch(b, batch_seconds);
  std::vector<double> ta, tb, r;
  for (int round = 0; round < rounds; ++round) {
    double t0 = thread_cpu_seconds();
    for (int i = 0; i < ka; ++i) a();
    const double da = (thread_cpu_seconds() - t0) / ka;
    t0 = thread_cpu_seconds();
    for (int i = 0; i < kb; ++i) b();
    const double db = (thread_cpu_seconds() - t0) / kb;
    ta.push_back(da);
    tb.push_back(db);
    r.push_back(da / db);
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  return {1e6 * median(ta), 1e6 * median(tb), median(r)};
}

}  // namespace maglev::bench
