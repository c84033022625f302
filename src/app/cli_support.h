#pragma once
/// @file Small pieces every verb uses: option validators, timing of `--repeat N`, output text.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <string>
#include <vector>

#include "app/verb_registry.h"
#include "core/json_io.h"

namespace maglev::app {

/// While alive, SIGINT and SIGTERM raise a flag instead of ending the process (the long verbs
/// poll it and stop cleanly, leaving their output as it was); the default actions are restored on
/// destruction. One at a time. The signal is kept for the exit code (interrupted_exit_code()).
class StopOnSignal {
 public:
  StopOnSignal() {
    flag().store(false);
    received().store(0);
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
  bool stopped() const { return flag().load(); }
  /// SIGINT or SIGTERM once one arrived, 0 before.
  static int signal_received() { return received().load(); }

 private:
  static std::atomic<bool>& flag() {
    static std::atomic<bool> f{false};  // lock-free: safe to store from a handler
    return f;
  }
  static std::atomic<int>& received() {
    static std::atomic<int> s{0};
    return s;
  }
  static void raise_flag(int sig) {
    received().store(sig);
    flag().store(true);
  }
};

/// The exit code of a run a signal ended: 128 + the signal's number, the shell's convention (130
/// SIGINT, 143 SIGTERM); kExitInterrupted when no signal was recorded.
inline int interrupted_exit_code() {
  const int sig = StopOnSignal::signal_received();
  return sig != 0 ? 128 + sig : kExitInterrupted;
}

/// The line of an output-writing verb that a signal stopped: the output is as it was.
inline int report_interrupted(const std::string& out_dir) {
  const int sig = StopOnSignal::signal_received();
  std::fprintf(stderr, "error: interrupted by %s, output left as it was, --out %s\n",
               sig == SIGTERM ? "SIGTERM" : "SIGINT", out_dir.c_str());
  return kExitInterrupted;
}

/// The one line every output-writing verb prints on success (stderr; none with --quiet): the
/// directory and the file to read first.
inline void report_written(const std::string& out_dir, const std::string& first_file, bool quiet) {
  if (quiet) return;
  std::string dir = out_dir;
  while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
  std::fprintf(stderr, "wrote %s (start with %s/%s)\n", dir.c_str(), dir.c_str(),
               first_file.c_str());
}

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
