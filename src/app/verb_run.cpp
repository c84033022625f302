// maglev run --config FILE --seconds S: the configured controller against the simulated plant in
// real time through the fixed-rate loop; prints the loop's timing statistics and the tracking
// error as JSON (experiments/realtime_run.h). Warnings about refused real-time scheduling or
// memory locking go to stderr. Ctrl-C ends the run early: the statistics so far, exit 130.
#include <atomic>
#include <memory>
#include <string>

#include "app/cli_support.h"
#include "app/verb_registry.h"
#include "experiments/config.h"
#include "experiments/realtime_run.h"
#include "manipulator/controller_kinds.h"

namespace {

struct Opts {
  std::string config;
  double seconds = 5.0;
  std::string controller;
  int priority = 80;
  int cpu = -1;
  bool no_lock = false;
  bool tolerate_overruns = false;
};

const bool registered = maglev::app::register_verb(
    {"run", "Run a controller against the simulated plant in real time; print loop timing",
     [](CLI::App& cmd) {
       auto o = std::make_shared<Opts>();
       cmd.add_option("--config", o->config, "configuration file (TOML); default: built-in")
           ->check(CLI::ExistingFile);
       cmd.add_option("--seconds", o->seconds, "real time to run, s (default 5)")
           ->check(CLI::Range(1e-3, 3600.0));
       std::string kinds;
       for (const auto& k : maglev::manipulator::kControllerKinds)
         kinds += (kinds.empty() ? "" : " | ") + std::string(k.name);
       cmd.add_option("--controller", o->controller, kinds + " (default: [simulate])");
       cmd.add_option("--priority", o->priority, "SCHED_FIFO priority, 0 = normal (default 80)")
           ->check(CLI::Range(0, 99));
       cmd.add_option("--cpu", o->cpu, "pin the loop thread to this CPU (default: none)")
           ->check(CLI::Range(-1, 1023));
       cmd.add_flag("--no-mlock", o->no_lock, "do not lock memory");
       cmd.add_flag("--tolerate-overruns", o->tolerate_overruns,
                    "count overruns without tripping the controller (timing on non-RT machines)");
       return [o](maglev::app::Output& out) {
         const maglev::experiments::Configuration config =
             o->config.empty() ? maglev::experiments::default_configuration()
                               : maglev::experiments::read_configuration(o->config);
         maglev::experiments::RealtimeRunOptions opts;
         opts.controller = o->controller;
         opts.seconds = o->seconds;
         opts.realtime_priority = o->priority;
         opts.cpu = o->cpu;
         opts.lock_memory = !o->no_lock;
         opts.trip_on_overrun = !o->tolerate_overruns;
         // Ctrl-C (or SIGTERM) ends the loop after its current cycle; the statistics of the
         // cycles run are still printed, with "interrupted": true, and the exit code is 130
         // (128 + SIGINT, the shell's convention for a run ended by the user).
         const auto result = [&] {
           const maglev::app::StopOnSignal ctrl_c;
           opts.stop = ctrl_c.stop();
           return maglev::experiments::run_realtime(config, opts);
         }();
         out.stdout_text = maglev::app::json_output(maglev::experiments::to_json(result));
         out.print_when_interrupted = true;
         return result.timing.interrupted ? maglev::app::kExitInterrupted : 0;
       };
     }});

}  // namespace
