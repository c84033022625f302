// maglev run (INTERFACES.md "The manipulator"): the configured controller against
// the simulated plant in real time. Short runs with normal scheduling so the test does not take
// the CPU from others; assertions on structure, not on jitter (CI machines are loaded).
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "app/test/run_program.h"

namespace maglev::test {
namespace {

TEST(RunVerb, PrintsTimingAndTrackingJson) {
  const ProgramResult r = run_maglev({"run", "--seconds", "0.3", "--controller", "pid",
                                      "--priority", "0", "--no-mlock", "--tolerate-overruns"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["controller"], "pid");
  EXPECT_EQ(j["seconds"], 0.3);
  const auto& t = j["timing"];
  // 10 kHz default: 3000 deadlines, each run or skipped
  EXPECT_EQ(t["rate_hz"], 10000.0);
  EXPECT_EQ(t["cycles_planned"], 3000);
  EXPECT_EQ(t["cycles_run"].get<long>() + t["missed_cycles"].get<long>(), 3000);
  for (const char* k : {"compute", "wakeup_latency", "period"})
    for (const char* s : {"min_us", "median_us", "p99_us", "max_us"})
      EXPECT_TRUE(t[k].contains(s)) << k << "." << s;
  EXPECT_LE(t["compute"]["median_us"].get<double>(), t["compute"]["max_us"].get<double>());
  EXPECT_FALSE(t["trip_on_overrun"].get<bool>());
  // overruns were only counted: the PID kept control and the tracking numbers exist
  EXPECT_EQ(t["trip_reason"], "none");
  EXPECT_TRUE(j["tracking"].contains("rms_um"));
  EXPECT_TRUE(j["tracking"]["rms_um"].contains("ex"));
}

TEST(RunVerb, MrHinfReportsTheErrorAgainstTheModelToo) {
  const ProgramResult r = run_maglev({"run", "--seconds", "0.2", "--controller", "mrhinf",
                                      "--priority", "0", "--no-mlock", "--tolerate-overruns"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["controller"], "mrhinf");
  EXPECT_TRUE(j["tracking"].contains("rms_um_vs_model"));
}

// A run shorter than the transient measures no sample: every tracking measure is null (0 would
// read as perfect tracking), and samples says 0.
TEST(RunVerb, NothingMeasuredIsNullNotZero) {
  const ProgramResult r = run_maglev({"run", "--seconds", "0.01", "--controller", "pid",
                                      "--priority", "0", "--no-mlock", "--tolerate-overruns"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const auto& tr = j["tracking"];
  EXPECT_EQ(tr["samples"], 0);
  for (const char* m : {"rms_um", "max_abs_um"})
    for (const char* ax : {"ex", "ey"}) EXPECT_TRUE(tr[m][ax].is_null()) << m << "." << ax;
}

TEST(RunVerb, BadInputIsExitTwoWithNothingOnStdout) {
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"run", "--seconds", "-1"},
           {"run", "--seconds", "0.1", "--controller", "nonsense"},
           {"run", "--config", "/nonexistent/file.toml"},
           {"run", "--priority", "120"}}) {
    const ProgramResult r = run_maglev(args);
    EXPECT_EQ(r.exit_code, 2) << args.back() << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << args.back();
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
  }
}

// Ctrl-C (SIGINT, sent here by `timeout -s INT` after 1 s of a 60 s run) ends the loop after its
// current cycle: the statistics of the cycles run are printed, marked interrupted, exit 130.
TEST(RunVerb, InterruptPrintsTheStatisticsSoFarAndExits130) {
  namespace fs = std::filesystem;
  const fs::path out = fs::temp_directory_path() / ("maglev_run_int_" + std::to_string(::getpid()));
  const std::string cmd = "timeout --preserve-status -s INT 1 " + shell_quote(MAGLEV_BINARY) +
                          " run --seconds 60 --controller pid --priority 0 --no-mlock "
                          "--tolerate-overruns >" +
                          shell_quote(out.string()) + " 2>/dev/null </dev/null";
  const auto t0 = std::chrono::steady_clock::now();
  const int status = std::system(cmd.c_str());
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_LT(wall, 30.0);  // stopped at the signal, not at the end of the 60 s
  std::ifstream in(out);
  const nlohmann::json j = nlohmann::json::parse(in);
  fs::remove(out);
  EXPECT_TRUE(j["timing"]["interrupted"].get<bool>());
  EXPECT_EQ(j["timing"]["cycles_planned"], 600000);
  EXPECT_LT(j["timing"]["cycles_run"].get<long>(), 600000);
  EXPECT_GT(j["timing"]["cycles_run"].get<long>(), 0);
}

}  // namespace
}  // namespace maglev::test
