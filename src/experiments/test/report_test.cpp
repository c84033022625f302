// report.md's verdicts computed from the data: which error has the paper's shape, and the sweep
// points where PID has no stable loop on the true plant.
#include <gtest/gtest.h>

#include <string>

#include "experiments/matrix.h"
#include "experiments/report.h"

namespace maglev::experiments {
namespace {

Configuration tiny() {
  Configuration c = default_configuration();
  c.experiment.controllers = {"pid", "mrhinf", "mrhinf_preshaped"};
  c.experiment.omega_over_pi = {0.5, 4.0};
  c.experiment.disturbance = "off";
  c.experiment.periods = 1;
  c.experiment.transient_s = 0.3;
  c.experiment.figures = false;
  c.experiment.sweep_controllers = {"pid", "mrhinf_preshaped"};
  c.experiment.sweep_ka_ks = {400.0, 800.0};
  c.experiment.sweep_model_error = {0.2};
  return c;
}

std::string line_with(const std::string& text, const std::string& needle) {
  const auto at = text.find(needle);
  if (at == std::string::npos) return {};
  const auto begin = text.rfind('\n', at) + 1;
  return text.substr(begin, text.find('\n', at) - begin);
}

TEST(Report, ShapeVerdictAndUnstableSweepPointsComeFromTheData) {
  const Configuration c = tiny();
  const Reproduction rep = analyse_reproduction(
      c, run_matrix(c, paper_matrix(c.experiment), make_manipulator_controller),
      run_matrix(c, sweep_matrix(c.experiment), make_manipulator_controller));
  const std::string md = report_markdown(rep, {}, ReportTiming{});

  // The shape verdict names a measure whose ratio to PID falls with ω, never the circle error
  // without pre-shaping when an error without the reference model's lag is there (its slow-end
  // ratio is several times PID's: SYSTEM.md, "What tracking error means").
  const std::string shape = line_with(md, "**Which error has the paper's shape**");
  ASSERT_FALSE(shape.empty());
  EXPECT_EQ(shape.find("nearest the paper's ≈1 at the slowest ω is **eq. 16 vs circle**"),
            std::string::npos)
      << shape;
  EXPECT_NE(shape.find("nearest the paper's ≈1 at the slowest ω is **"), std::string::npos)
      << shape;

  // K_a·K_s = 400 with 20 % deviation: the true x gain b·0.8·400 = 704 is below Table 1's PID
  // stability limit g ≈ 743 on x (SYSTEM.md, manipulator/admissible_range.h), so PID has no stable
  // loop there; at 800 (g = 1408) it has.
  const std::string at400 = line_with(md, "| 400 | 20 % |");
  const std::string at800 = line_with(md, "| 800 | 20 % |");
  EXPECT_NE(at400.find("PID unstable on the true x axis"), std::string::npos) << at400;
  EXPECT_NE(at800.find("PID stable"), std::string::npos) << at800;
}

}  // namespace
}  // namespace maglev::experiments
