#pragma once
/// @file What `maglev care` and `maglev dare` share: the options, the call, the output
/// (INTERFACES.md: X, K, closed_loop_poles, relative_residual, timing; plus the optional keys
/// condition_estimate, method and status). No stabilising solution → NoSolution (exit 3).
#include <CLI/CLI.hpp>

#include "app/verb_registry.h"

namespace maglev::app {

Runner setup_riccati_verb(CLI::App& cmd, bool discrete);

}  // namespace maglev::app
