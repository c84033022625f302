// maglev run --config FILE --seconds S: the configured controller against the simulated plant in
// real time through the fixed-rate loop; prints the loop's timing statistics and the tracking
// error as JSON (experiments/realtime_run.h). A trip puts one "warning: ..." line on stderr.
// Ctrl-C ends the run early: the statistics so far, exit 130.
#include <atomic>
#include <cstdio>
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
           ->type_name("FILE");
       maglev::app::add_number_option(cmd, "--seconds", o->seconds,
                                      "real time to run, s (default 5)",
                                      maglev::app::NumberRange{1e-3, 3600.0});
       std::string kinds;
       for (const auto& k : maglev::manipulator::kControllerKinds)
         kinds += (kinds.empty() ? "" : "|") + std::string(k.name);
       cmd.add_option("--controller", o->controller,
                      "the controller to run (default: [simulate].controller of the "
                      "configuration)")
           ->type_name(kinds);
       maglev::app::add_int_option(cmd, "--priority", o->priority,
                                   "SCHED_FIFO priority of the loop thread, 0 = normal "
                                   "scheduling (default 80; without permission: normal "
                                   "scheduling and one warning line)",
                                   0, 99);
       maglev::app::add_int_option(cmd, "--cpu", o->cpu,
                                   "pin the loop thread to this CPU, -1 = no pinning (default)", -1,
                                   1023);
       cmd.add_flag("--no-mlock", o->no_lock,
                    "do not lock the process's memory (mlockall; by default locked when "
                    "permitted, so that no page fault delays a cycle)");
       cmd.add_flag("--tolerate-overruns", o->tolerate_overruns,
                    "count overruns (cycles past their deadline) without tripping the controller: "
                    "for timing on machines without real-time scheduling");
       cmd.footer(
           "Prints JSON {\"controller\", \"seconds\", \"path\", \"disturbance\", \"timing\": "
           "the loop's statistics (cycles, overruns, trip_reason, compute/wakeup/period in us), "
           "\"tracking\": {\"samples\", \"rms_um\", \"max_abs_um\", ...} after the "
           "transient}. A measure of no sample is null. When the controller trips (a missed "
           "deadline, a measurement out of range), one line on stderr says where and what to "
           "try; the statistics cover the cycles before the trip.\n"
           "Exit codes: 0 done (also after a trip); 2 invalid input (one line \"error: what, "
           "where\" on stderr, nothing on stdout); 3 a synthesis without a solution; 128 + "
           "the signal's number when interrupted (130 for Ctrl-C; the statistics so far, "
           "\"interrupted\": true).");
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
         const std::string summary = maglev::experiments::trip_summary(result);
         if (!summary.empty()) std::fprintf(stderr, "warning: %s\n", summary.c_str());
         out.print_when_interrupted = true;
         return result.timing.interrupted ? maglev::app::kExitInterrupted : 0;
       };
     }});

}  // namespace
