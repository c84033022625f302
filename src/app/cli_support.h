#pragma once
/// @file Small pieces every verb uses: option validators, timing of `--repeat N`, output text.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <string>
#include <vector>

#include "core/json_io.h"

namespace maglev::app {

/// While alive, SIGINT and SIGTERM raise a flag instead of ending the process (the long verbs
/// poll it and stop cleanly); the default actions are restored on destruction. One at a time.
class StopOnSignal {
 public:
  StopOnSignal() {
    flag().store(false);
    std::signal(SIGINT, raise_flag);
    std::signal(SIGTERM, raise_flag);
  }
  ~StopOnSignal() {
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
  }
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;
  const std::atomic<bool>* stop() const { return &flag(); }

 private:
  static std::atomic<bool>& flag() {
    static std::atomic<bool> f{false};  // lock-free: safe to store from a handler
    return f;
  }
  static void raise_flag(int) { flag().store(true); }
};

/// Runs `solve` `repeats` times and returns the median wall time of one call in seconds
/// (INTERFACES.md `--repeat N`: in process, parsing excluded). The last result is kept by the
/// caller's lambda.
template <class Solve>
double median_seconds(int repeats, Solve&& solve) {
  std::vector<double> t;
  t.reserve(static_cast<std::size_t>(std::max(repeats, 1)));
  for (int i = 0; i < std::max(repeats, 1); ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    solve();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::nth_element(t.begin(), t.begin() + static_cast<long>(t.size() / 2), t.end());
  return t[t.size() / 2];
}

inline Json timing_json(int repeats, double median_s) {
  return Json{{"repeats", repeats}, {"median_s", median_s}};
}

/// The text printed for a JSON result: indented, newline-terminated.
inline std::string json_output(const Json& j) { return dump_json(j, 1) + "\n"; }

/// `--repeat N` accepts 1 … 1e6.
inline CLI::Option* add_repeat_option(CLI::App& cmd, int& repeats) {
  return cmd.add_option("--repeat", repeats, "solve N times, report the median time of one solve")
      ->check(CLI::Range(1, 1000000));
}

}  // namespace maglev::app
