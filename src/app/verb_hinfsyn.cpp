// `maglev hinfsyn PLANT.json --nmeas NY --ncon NU [--gmax G] [--tol T] [--repeat N]`
// (INTERFACES.md): H∞ synthesis by γ-iteration; prints γ, the central controller and its
// closed-loop certificate. Exit 3 naming the reason when there is no solution.
#include <cmath>
#include <memory>
#include <string>

#include "app/cli_support.h"
#include "app/verb_registry.h"
#include "core/errors.h"
#include "lti/system_json.h"
#include "synthesis/generalized_plant.h"
#include "synthesis/hinf_synthesis.h"

namespace {

struct Opts {
  std::string file;
  long long nmeas = 0, ncon = 0;
  double gmax = std::numeric_limits<double>::infinity();
  double tol = 1e-4;
  int repeats = 1;
};

std::string range_error(const char* option, long long value, long long count, const char* what,
                        const std::string& file) {
  return std::string(option) + " " + std::to_string(value) + " out of range 1.." +
         std::to_string(count - 1) + " (the plant has " + std::to_string(count) + " " + what +
         "), " + file;
}

const bool registered = maglev::app::register_verb(
    {"hinfsyn", "H-infinity synthesis (gamma-iteration, central controller) on a generalised plant",
     [](CLI::App& cmd) {
       auto o = std::make_shared<Opts>();
       cmd.add_option("PLANT.json", o->file, "generalised plant (system JSON)")->required();
       cmd.add_option("--nmeas", o->nmeas, "number of measurements (last outputs)")->required();
       cmd.add_option("--ncon", o->ncon, "number of controls (last inputs)")->required();
       cmd.add_option("--gmax", o->gmax, "upper bound of the gamma search")
           ->check(CLI::PositiveNumber);
       cmd.add_option("--tol", o->tol, "relative tolerance on gamma (default 1e-4)")
           ->check(CLI::Range(1e-12, 0.5));
       maglev::app::add_repeat_option(cmd, o->repeats);
       return [o](maglev::app::Output& out) {
         using namespace maglev;
         const lti::StateSpace sys = lti::read_system_file(o->file);
         if (o->ncon < 1 || o->ncon >= sys.nu())
           throw InvalidInput(range_error("--ncon", o->ncon, sys.nu(), "inputs", o->file));
         if (o->nmeas < 1 || o->nmeas >= sys.ny())
           throw InvalidInput(range_error("--nmeas", o->nmeas, sys.ny(), "outputs", o->file));
         const synthesis::GeneralizedPlant P(sys, o->nmeas, o->ncon);
         synthesis::HinfOptions opt;
         opt.gmax = o->gmax;
         opt.tol = o->tol;
         synthesis::HinfResult r;
         const double t =
             app::median_seconds(o->repeats, [&] { r = synthesis::hinf_synthesis(P, opt); });
         if (r.status != Status::kSolved) throw NoSolution(r.message + ", " + o->file);
         Json j;
         j["gamma"] = number_to_json(r.gamma);
         j["K"] = lti::system_to_json(r.K);
         j["closed_loop"] = Json{{"hinf_norm", number_to_json(r.closed_loop_norm)},
                                 {"stable", r.closed_loop_stable},
                                 {"max_pole_real", number_to_json(r.closed_loop_max_pole_real)}};
         j["timing"] = app::timing_json(o->repeats, t);
         out.stdout_text = app::json_output(j);
         return 0;
       };
     }});

}  // namespace
