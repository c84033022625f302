// maglev design [--config FILE] [--out DIR] (INTERFACES.md, "The manipulator"): designs every
// controller of the configuration for all six axes (manipulator::design_all) and writes them, the
// comparison of the published and synthesised H-infinity parts, the admissible K_a*K_s ranges and
// the full configuration used. Without --out: the JSON summary on stdout.
#include <memory>
#include <string>

#include "app/cli_support.h"
#include "app/verb_registry.h"
#include "core/atomic_file.h"
#include "core/errors.h"
#include "experiments/config.h"
#include "manipulator/config.h"
#include "manipulator/design.h"

namespace {

struct Opts {
  std::string config;
  std::string out;
};

}  // namespace

static const bool registered = maglev::app::register_verb(
    {"design",
     "Design every manipulator controller (MRC, H-infinity from the weights, PID) for all six "
     "axes; write the controllers, the comparison with eq. 16 and the admissible K_a*K_s",
     [](CLI::App& cmd) {
       auto opts = std::make_shared<Opts>();
       cmd.add_option("--config", opts->config,
                      "configuration (the full TOML of config/default.toml; design uses [model] "
                      "and [controller], checks every section; default: built-in)");
       cmd.add_option("--out", opts->out,
                      "directory for design.json, controllers.json, comparison.json, "
                      "comparison.md, admissible_ranges.json, config.toml");
       return [opts](maglev::app::Output& out) {
         using namespace maglev;
         const manipulator::DesignConfig cfg =
             opts->config.empty() ? manipulator::DesignConfig{}
                                  : experiments::read_design_configuration(opts->config);
         const manipulator::DesignOutput d = manipulator::design_all(cfg.model, cfg.controller);
         if (opts->out.empty()) {
           out.stdout_text = app::json_output(d.summary);
           return 0;
         }
         ensure_directory(opts->out);
         const std::string dir = opts->out + "/";
         write_file_atomic(dir + "design.json", app::json_output(d.summary));
         write_file_atomic(dir + "controllers.json", app::json_output(d.controllers));
         write_file_atomic(dir + "comparison.json", app::json_output(d.comparison));
         write_file_atomic(dir + "comparison.md", d.comparison_markdown);
         write_file_atomic(dir + "admissible_ranges.json", app::json_output(d.admissible));
         write_file_atomic(dir + "config.toml", manipulator::toml_text(manipulator::to_toml(cfg)));
         return 0;
       };
     }});
