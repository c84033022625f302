// maglev c2d SYS.json --ts T [--method zoh|foh|tustin] [--prewarp W]   (INTERFACES.md)
#include <memory>

#include "app/cli_support.h"
#include "app/number_parsing.h"
#include "app/verb_registry.h"
#include "lti/discretize.h"
#include "lti/system_json.h"

namespace {

// The block exponential of order n + 2m costs ~30 (n + 2m)³ flops: beyond this order the run
// would take minutes, which INTERFACES.md counts as a hang; such input is refused as too large.
constexpr long kMaxExponentialOrder = 1500;

struct Options {
  std::string file, ts, method = "zoh", prewarp;
};

const bool registered = maglev::app::register_verb(
    {"c2d", "Discretise a continuous system (zoh, foh, tustin, tustin with prewarp)",
     [](CLI::App& cmd) {
       auto o = std::make_shared<Options>();
       cmd.add_option("SYS.json", o->file, "the continuous system (JSON, INTERFACES.md)")
           ->required();
       cmd.add_option("--ts", o->ts, "sample time T in seconds (> 0)")->required();
       cmd.add_option("--method", o->method, "zoh (default), foh or tustin")
           ->check(CLI::IsMember({"zoh", "foh", "tustin"}));
       cmd.add_option("--prewarp", o->prewarp,
                      "tustin only: frequency W in rad/s (0 < W < pi/T) where the discrete "
                      "response equals the continuous one");
       cmd.footer("Prints the discrete system as JSON with Ts = T.");
       return [o](maglev::app::Output& out) {
         using namespace maglev;
         const double ts = app::parse_number(o->ts, "--ts");
         if (!(ts > 0.0)) throw InvalidInput("--ts: must be > 0, command line");
         double prewarp = 0.0;
         if (!o->prewarp.empty()) {
           prewarp = app::parse_number(o->prewarp, "--prewarp");
           if (!(prewarp > 0.0)) throw InvalidInput("--prewarp: must be > 0, command line");
           if (o->method != "tustin")
             throw InvalidInput("--prewarp: applies to --method tustin only, command line");
         }
         const lti::StateSpace sys = lti::read_system_file(o->file);
         if (sys.nx() + 2 * sys.nu() > kMaxExponentialOrder)
           throw InvalidInput("system too large for c2d (states + 2*inputs > " +
                              std::to_string(kMaxExponentialOrder) + "), " + o->file);
         lti::StateSpace d;
         try {
           d = lti::c2d(sys, ts, lti::discretization_method_from_string(o->method), prewarp);
         } catch (const InvalidInput& e) {
           throw InvalidInput(std::string(e.what()) + ", " + o->file);
         }
         out.stdout_text = app::json_output(lti::system_to_json(d));
         return 0;
       };
     }});

}  // namespace
