// report.md's verdicts computed from the data: which error has the paper's shape, and the sweep
// points where PID has no stable loop on the true plant; the verdict first; every table of every
// generated markdown file (report.md with and without the sweep, design's comparison.md) well
// formed; no ratio table printing one column twice.
#include <gtest/gtest.h>

#include <map>
#include <sstream>
#include <string>

#include "core/markdown_table.h"
#include "experiments/matrix.h"
#include "experiments/report.h"
#include "manipulator/design.h"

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

/// One table of a markdown text: the heading above it and its rows' cells.
struct Table {
  std::string heading;
  int first_line = 0;
  std::vector<std::vector<std::string>> rows;  ///< header, separator, rows
};

std::vector<Table> tables_of(const std::string& md) {
  std::vector<Table> tables;
  std::istringstream in(md);
  std::string heading;
  bool inside = false;
  int n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    if (line.rfind("#", 0) == 0) heading = line;
    if (line.empty() || line[0] != '|') {
      inside = false;
      continue;
    }
    if (!inside) tables.push_back({heading, n, {}});
    inside = true;
    tables.back().rows.push_back(markdown_row_cells(line));
  }
  return tables;
}

/// GFM's table form: a header, a separator of --- cells, rows, all with the header's cell count.
void expect_well_formed(const std::string& md, const std::string& what) {
  const std::vector<Table> tables = tables_of(md);
  EXPECT_FALSE(tables.empty()) << what;
  for (const Table& t : tables) {
    ASSERT_GE(t.rows.size(), 2u) << what << ", table at line " << t.first_line;
    const std::size_t cells = t.rows[0].size();
    for (const std::string& c : t.rows[1]) EXPECT_EQ(c, "---") << what << " line " << t.first_line;
    for (std::size_t i = 1; i < t.rows.size(); ++i)
      EXPECT_EQ(t.rows[i].size(), cells) << what << ", table at line " << t.first_line << ", row "
                                         << i << " (" << t.heading << ")";
  }
}

Configuration every_controller_both_cases() {
  Configuration c = tiny();
  c.experiment.controllers = default_configuration().experiment.controllers;
  c.experiment.disturbance = "both";
  c.experiment.omega_over_pi = {2.0, 4.0};  // short periods: the tables' form, not the paper's
  return c;
}

/// The runs of every_controller_both_cases, once for the tests below.
const MatrixResult& paper_runs() {
  static const MatrixResult runs = [] {
    const Configuration c = every_controller_both_cases();
    return run_matrix(c, paper_matrix(c.experiment), make_manipulator_controller);
  }();
  return runs;
}

TEST(Report, EveryGeneratedMarkdownTableIsWellFormed) {
  const Configuration c = every_controller_both_cases();
  const MatrixResult& paper = paper_runs();
  const std::string plain =
      report_markdown(analyse_reproduction(c, paper, std::nullopt), {}, ReportTiming{});
  const std::string swept = report_markdown(
      analyse_reproduction(c, paper,
                           run_matrix(c, sweep_matrix(c.experiment), make_manipulator_controller)),
      {}, ReportTiming{});
  const std::string comparison = manipulator::design_all(c.model, c.controller).comparison_markdown;
  expect_well_formed(plain, "report.md");
  expect_well_formed(swept, "report.md with the sweep");
  expect_well_formed(comparison, "comparison.md");
  // The cells that hold a pipe stay one cell each.
  const auto has_header = [](const std::string& md, const std::string& cell) {
    for (const Table& t : tables_of(md))
      for (const std::string& h : t.rows[0])
        if (h == cell) return true;
    return false;
  };
  EXPECT_TRUE(has_header(comparison, "|S(0)|"));
  EXPECT_TRUE(has_header(plain, "max |e_x|"));
}

TEST(Report, VerdictComesFirstAndRatioTablesHoldRatiosOnly) {
  const Configuration c = every_controller_both_cases();
  const std::string md = report_markdown(
      analyse_reproduction(
          c, run_matrix(c, paper_matrix(c.experiment), make_manipulator_controller), std::nullopt),
      {}, ReportTiming{});
  // The first section is the verdict, and its table is the document's first table.
  const auto verdict = md.find("\n## Verdict\n");
  ASSERT_NE(verdict, std::string::npos);
  EXPECT_EQ(md.find("\n## "), verdict);
  const std::vector<Table> tables = tables_of(md);
  ASSERT_FALSE(tables.empty());
  EXPECT_EQ(tables.front().heading, "## Verdict");
  for (const Table& t : tables) {
    const bool ratios = t.heading.find("MR-H∞ / PID RMS") != std::string::npos ||
                        t.heading.find("Disturbed / undisturbed") != std::string::npos;
    if (!ratios) continue;
    // No absolute values among the ratios (they have a table of their own) ...
    for (const std::string& h : t.rows[0]) EXPECT_EQ(h.find("µm"), std::string::npos) << h;
    // ... and no column printed twice: equal columns are printed once and named below.
    std::map<std::vector<std::string>, std::string> columns;
    for (std::size_t j = 0; j < t.rows[0].size(); ++j) {
      std::vector<std::string> cells;
      for (std::size_t i = 2; i < t.rows.size(); ++i) cells.push_back(t.rows[i][j]);
      const auto [at, fresh] = columns.emplace(cells, t.rows[0][j]);
      EXPECT_TRUE(fresh) << t.heading << ": " << t.rows[0][j] << " repeats " << at->second;
    }
  }
  EXPECT_NE(md.find("### The RMS compared (µm)"), std::string::npos);
}

}  // namespace
}  // namespace maglev::experiments
