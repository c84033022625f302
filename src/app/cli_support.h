#pragma once
/// @file Small pieces every verb uses: option validators, timing of `--repeat N`, output text.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "core/json_io.h"

namespace maglev::app {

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
