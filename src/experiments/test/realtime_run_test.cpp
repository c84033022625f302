// experiments::to_json and trip_summary of a `maglev run` that tripped before measuring anything
// (issue 17: a trip on missed_deadline at cycle 1–6 reported rms_um 0.0 with samples 0 and said
// nothing on stderr).
#include "experiments/realtime_run.h"

#include <gtest/gtest.h>

#include <string>

namespace maglev::experiments {
namespace {

RealtimeRunResult tripped_at_cycle_3() {
  RealtimeRunResult r;
  r.controller = "pid";
  r.seconds = 5.0;
  r.transient_s = 0.5;
  r.timing.cycles_planned = 50000;
  r.timing.cycles_run = 4;
  r.timing.trip_reason = rt::TripReason::kMissedDeadline;
  r.timing.first_trip_cycle = 3;
  r.timing.compute.samples = 4;
  r.trip_time_s = 3e-4;
  r.has_model = true;  // vs_path and vs_model: no sample (default ErrorStats)
  return r;
}

TEST(RealtimeRunJson, NothingMeasuredIsNullOnEveryMeasure) {
  const Json j = to_json(tripped_at_cycle_3());
  const Json& t = j.at("tracking");
  EXPECT_EQ(t.at("samples"), 0);
  for (const char* m : {"rms_um", "max_abs_um", "rms_um_vs_model"})
    for (const char* ax : {"ex", "ey"}) EXPECT_TRUE(t.at(m).at(ax).is_null()) << m << "." << ax;
  // a timing statistic of no sample has no values either; one with samples keeps them
  const Json& timing = j.at("timing");
  EXPECT_EQ(timing.at("period").at("samples"), 0);
  EXPECT_TRUE(timing.at("period").at("median_us").is_null());
  EXPECT_TRUE(timing.at("compute").at("median_us").is_number());
  EXPECT_EQ(timing.at("trip_reason"), "missed_deadline");
}

TEST(RealtimeRunJson, TripSummaryIsOneLineWithTheCycleTheReasonAndWhatToTry) {
  const std::string s = trip_summary(tripped_at_cycle_3());
  EXPECT_EQ(s.find('\n'), std::string::npos);
  for (const char* part : {"missed_deadline", "at cycle 3 of 50000", "0 samples measured", "null",
                           "--tolerate-overruns", "controller.sample_rate_hz"})
    EXPECT_NE(s.find(part), std::string::npos) << part << " not in: " << s;
  RealtimeRunResult ok = tripped_at_cycle_3();
  ok.timing.trip_reason = rt::TripReason::kNone;
  EXPECT_EQ(trip_summary(ok), "");
}

}  // namespace
}  // namespace maglev::experiments
