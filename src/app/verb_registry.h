#pragma once
/// @file How a verb joins the command line. Each verb lives in its own file app/verb_<name>.cpp
/// and registers itself with a static object:
///
///   namespace { struct Opts { std::string file; double ts = 0; }; }
///   static const bool registered = maglev::app::register_verb({
///       "c2d", "Discretise a continuous system",
///       [](CLI::App& cmd) {
///         auto opts = std::make_shared<Opts>();
///         cmd.add_option("SYS.json", opts->file)->required();
///         return [opts](maglev::app::Output& out) { ...; out.stdout_text = ...; return 0; };
///       }});
///
/// The runner returns the exit code; it throws InvalidInput (exit 2) or NoSolution (exit 3) with a
/// one-line message naming what and where. Nothing reaches stdout unless the verb succeeds: the
/// verb puts its whole result in Output, and main prints it at the end.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace maglev::app {

struct Output {
  std::string stdout_text;  ///< printed by main only when the runner returns 0
};

using Runner = std::function<int(Output&)>;

struct Verb {
  std::string name;
  std::string description;
  /// Declares the verb's options on its subcommand and returns what runs it.
  std::function<Runner(CLI::App&)> setup;
};

/// Adds a verb; called from static initialisers in verb files. Returns true.
bool register_verb(Verb verb);

/// Every registered verb, in name order.
const std::vector<Verb>& registered_verbs();

}  // namespace maglev::app
