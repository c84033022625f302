// maglev simulate --config FILE --out DIR: one closed-loop run ([simulate] of the configuration),
// writing its time series (CSV) and summary (JSON). Parses, calls experiments::simulate.
#include <atomic>
#include <cstdio>
#include <memory>
#include <string>

#include "app/cli_support.h"
#include "app/verb_registry.h"
#include "experiments/reproduce.h"

namespace {

struct Opts {
  std::string config;
  std::string out;
};

const bool registered = maglev::app::register_verb(
    {"simulate", "One closed-loop run of the [simulate] section: time series CSV and summary JSON",
     [](CLI::App& cmd) {
       auto o = std::make_shared<Opts>();
       cmd.add_option("--config", o->config, "configuration TOML")->required();
       cmd.add_option("--out", o->out, "output directory")->required();
       return [o](maglev::app::Output& out) {
         using namespace maglev::experiments;
         const Configuration cfg = read_configuration(o->config);
         const SimulateSummary s = [&] {
           const maglev::app::StopOnSignal ctrl_c;
           return simulate(cfg, o->out, ctrl_c.stop());
         }();
         if (s.stopped) {
           std::fprintf(stderr, "error: interrupted, nothing written, %s\n", o->out.c_str());
           return maglev::app::kExitInterrupted;
         }
         out.stdout_text = maglev::app::json_output(s.summary);
         return 0;
       };
     }});

}  // namespace
