// maglev hinfnorm SYS.json [--tol T] [--repeat N] (INTERFACES.md): the peak gain of a system and
// where it peaks, by norms::hinf_norm.
#include <memory>
#include <string>

#include "app/cli_support.h"
#include "app/verb_registry.h"
#include "core/errors.h"
#include "lti/system_json.h"
#include "norms/hinf_norm.h"

namespace {

struct Opts {
  std::string file;
  double tol = 1e-6;
  int repeats = 1;
};

}  // namespace

static const bool registered = maglev::app::register_verb(
    {"hinfnorm", "H-infinity norm (peak gain) of a system and its peak frequency",
     [](CLI::App& cmd) {
       auto opts = std::make_shared<Opts>();
       cmd.add_option("SYS.json", opts->file, "the system (INTERFACES.md JSON)")->required();
       cmd.add_option("--tol", opts->tol, "relative tolerance, in (0, 0.1] (default 1e-6)");
       maglev::app::add_repeat_option(cmd, opts->repeats);
       return [opts](maglev::app::Output& out) {
         using namespace maglev;
         if (!(opts->tol > 0.0 && opts->tol <= 0.1))
           throw InvalidInput("--tol must lie in (0, 0.1], got " + std::to_string(opts->tol) +
                              ", command line");
         const lti::StateSpace sys = lti::read_system_file(opts->file);
         norms::HinfNormOptions o;
         o.tol = opts->tol;
         norms::HinfNormResult r;
         const double t = app::median_seconds(opts->repeats, [&] { r = norms::hinf_norm(sys, o); });
         if (!has_solution(r.status))
           throw NoSolution("the H-infinity norm could not be computed: " + r.message + ", " +
                            opts->file);
         const Json j{{"norm", number_to_json(r.norm)},
                      {"frequency", number_to_json(r.frequency)},
                      {"stable", r.stable},
                      {"timing", app::timing_json(opts->repeats, t)}};
         out.stdout_text = app::json_output(j);
         return 0;
       };
     }});
