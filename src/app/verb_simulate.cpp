// maglev simulate [--config FILE] --out DIR: one closed-loop run ([simulate] of the
// configuration), writing its time series (CSV), summary (JSON) and configuration to DIR, whole
// or not at all. Parses, calls experiments::simulate. Nothing on stdout; on stderr one closing
// line "wrote DIR (start with DIR/summary.json)".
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
  bool quiet = false;
};

const bool registered = maglev::app::register_verb(
    {"simulate", "One closed-loop run of the [simulate] section: time series CSV and summary JSON",
     [](CLI::App& cmd) {
       auto o = std::make_shared<Opts>();
       cmd.add_option("--config", o->config,
                      "configuration TOML (default: the shipped defaults, config/default.toml)");
       cmd.add_option("--out", o->out,
                      "output directory: timeseries.csv, summary.json, config_used.toml")
           ->required();
       cmd.add_flag("--quiet", o->quiet, "no closing line on stderr");
       cmd.footer(
           maglev::app::directory_footer("timeseries.csv, summary.json and config_used.toml"));
       return [o](maglev::app::Output&) {
         using namespace maglev::experiments;
         const maglev::app::StopOnSignal ctrl_c;  // first: no signal can cut a write short
         const Configuration cfg =
             o->config.empty() ? default_configuration() : read_configuration(o->config);
         const SimulateSummary s = simulate(cfg, o->out, ctrl_c.stop());
         if (s.stopped) return maglev::app::report_interrupted(o->out);
         maglev::app::report_written(o->out, "summary.json", o->quiet);
         return 0;
       };
     }});

}  // namespace
