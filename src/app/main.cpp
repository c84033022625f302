// maglev: the command line (INTERFACES.md). Parses, calls one library function per verb, writes.
// Exit codes: 0 done; 2 invalid input; 3 valid input without a solution. One `error: ...` line on
// stderr otherwise, and nothing on stdout.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <iostream>
#include <map>
#include <new>

#include "app/cli_support.h"
#include "app/verb_registry.h"
#include "core/errors.h"
#include "mateq/blas_threads.h"

namespace {

int fail(int code, const std::string& message) {
  std::string line = message;
  for (char& c : line)
    if (c == '\n' || c == '\r') c = ' ';
  std::fprintf(stderr, "error: %s\n", line.c_str());
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace maglev;
  mateq::use_single_threaded_blas();  // small matrices; results independent of the core count
  try {
    CLI::App app{
        "maglev: design, run and simulate the MR-H-infinity controller of a 6-DOF magnetically "
        "levitated fine manipulator, and a robust-control toolkit (state space, c2d, frequency "
        "response, lsim, CARE/DARE, H-infinity norm and synthesis) on JSON files.",
        "maglev"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "maglev 0.1.0");
    std::map<std::string, app::Runner> runners;
    for (const auto& verb : app::registered_verbs()) {
      CLI::App* cmd = app.add_subcommand(verb.name, verb.description);
      runners[verb.name] = verb.setup(*cmd);
    }
    try {
      app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
      return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
      return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
      return app.exit(e);
    } catch (const CLI::ParseError& e) {
      return fail(2, std::string(e.what()) + ", command line");
    }
    for (auto* sub : app.get_subcommands()) {
      app::Output out;
      const int code = runners.at(sub->get_name())(out);
      if (code == 0 || (code == app::kExitInterrupted && out.print_when_interrupted)) {
        std::fwrite(out.stdout_text.data(), 1, out.stdout_text.size(), stdout);
        if (std::fflush(stdout) != 0) return fail(2, "cannot write the result, stdout");
      }
      // 128 + the signal that stopped the run (130 SIGINT, 143 SIGTERM).
      return code == app::kExitInterrupted ? app::interrupted_exit_code() : code;
    }
    return fail(2, "no verb given, command line (see maglev --help)");
  } catch (const InvalidInput& e) {
    return fail(2, e.what());
  } catch (const NoSolution& e) {
    return fail(3, e.what());
  } catch (const std::bad_alloc&) {
    return fail(2, "out of memory (input too large?), input");
  } catch (const std::exception& e) {
    return fail(2, std::string("internal error: ") + e.what() + ", maglev");
  }
}
