// maglev dare PROBLEM.json [--repeat N]: the stabilising solution of the discrete algebraic
// Riccati equation (INTERFACES.md). Parses, calls mateq::solve_dare, formats.
#include <memory>

#include "app/cli_support.h"
#include "app/riccati_verb.h"
#include "app/verb_registry.h"

namespace {

const bool registered = maglev::app::register_verb(
    {"dare", "Stabilising solution of the discrete algebraic Riccati equation",
     [](CLI::App& cmd) { return maglev::app::setup_riccati_verb(cmd, /*discrete=*/true); }});

}  // namespace
