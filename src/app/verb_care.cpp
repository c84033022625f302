// maglev care PROBLEM.json [--repeat N]: the stabilising solution of the continuous algebraic
// Riccati equation (INTERFACES.md). Parses, calls mateq::solve_care, formats.
#include <memory>

#include "app/cli_support.h"
#include "app/riccati_verb.h"
#include "app/verb_registry.h"

namespace {

const bool registered = maglev::app::register_verb(
    {"care", "Stabilising solution of the continuous algebraic Riccati equation",
     [](CLI::App& cmd) { return maglev::app::setup_riccati_verb(cmd, /*discrete=*/false); }});

}  // namespace
