// maglev reproduce [--config FILE] [--sweep] --out DIR: the paper's whole experiment matrix
// (INTERFACES.md). Parses, calls experiments::reproduce, reports. No math here.
#include <atomic>
#include <cstdio>
#include <memory>
#include <string>

#include "app/cli_support.h"
#include "app/verb_registry.h"
#include "core/errors.h"
#include "experiments/reproduce.h"

namespace {

struct Opts {
  std::string config;
  std::string out;
  bool sweep = false;
  bool quiet = false;
};

const bool registered = maglev::app::register_verb(
    {"reproduce",
     "Run the paper's experiment matrix on the simulated machine; write report.md, "
     "results.json, figures and CSV time series to DIR",
     [](CLI::App& cmd) {
       auto o = std::make_shared<Opts>();
       cmd.add_option("--config", o->config,
                      "configuration TOML (default: the shipped defaults, "
                      "config/default.toml)");
       cmd.add_option("--out", o->out, "output directory")->required();
       cmd.add_flag("--sweep", o->sweep,
                    "also the sensitivity sweep over K_a*K_s and the model "
                    "deviation ([experiment] sweep_*)");
       cmd.add_flag("--quiet", o->quiet, "no progress lines on stderr");
       return [o](maglev::app::Output& out) {
         using namespace maglev::experiments;
         const Configuration cfg =
             o->config.empty() ? default_configuration() : read_configuration(o->config);
         ReproduceOptions opt;
         opt.sweep = o->sweep;
         opt.progress = o->quiet ? nullptr : stderr;
         const ReproduceSummary s = [&] {
           const maglev::app::StopOnSignal ctrl_c;
           opt.stop = ctrl_c.stop();
           return reproduce(cfg, o->out, opt);
         }();
         if (s.stopped) {
           std::fprintf(stderr, "error: interrupted, nothing written, %s\n", o->out.c_str());
           return maglev::app::kExitInterrupted;
         }
         if (!o->quiet)
           std::fprintf(stderr,
                        "reproduce: %d runs, %lld controller steps, simulation %.2f s wall "
                        "(%.2f M steps/s per core), total %.2f s; report in %s/report.md\n",
                        s.runs, static_cast<long long>(s.steps), s.simulation_wall_s,
                        s.steps_per_s_per_core / 1e6, s.wall_s, o->out.c_str());
         out.stdout_text = o->out + "/report.md\n";
         return 0;
       };
     }});

}  // namespace
