// `maglev dare` against the contract of INTERFACES.md: the published cases of tests/data/dare
// (X to 1e-8), the closed loop inside the unit circle, exit 3 with the named reason, exit 2 on an
// invalid problem.
#include <gtest/gtest.h>

#include <filesystem>

#include "app/test/run_cli.h"
#include "core/json_io.h"

namespace maglev::app::test {
namespace {

constexpr double kPublishedTol = 1e-8;  // run-cases' criterion for the stabilising X

TEST(DareVerb, PublishedCases) {
  int cases = 0;
  for (const auto& e :
       std::filesystem::directory_iterator(std::filesystem::path(MAGLEV_TEST_DATA) / "dare")) {
    SCOPED_TRACE(e.path().string());
    const CliResult r = run_cli({"dare", (e.path() / "problem.json").string(), "--repeat", "2"});
    ASSERT_EQ(r.code, 0) << r.err;
    const Json j = parse_json(r.out, "stdout");
    const Json x = read_json_file((e.path() / "expected.json").string());
    const Matrix X = matrix_from_json(j.at("X"), "X"), X0 = matrix_from_json(x.at("X"), "X");
    EXPECT_LT((X - X0).norm() / X0.norm(), kPublishedTol);
    for (const auto& p : j.at("closed_loop_poles"))
      EXPECT_LT(std::hypot(p.at(0).get<double>(), p.at(1).get<double>()), 1.0);
    EXPECT_EQ(j.at("timing").at("repeats").get<int>(), 2);
    ++cases;
  }
  EXPECT_GE(cases, 3);
}

TEST(DareVerb, NoStabilisingSolutionExits3) {
  // A = diag(2, 0.5), B = [0; 1]: the mode at 2 cannot be reached.
  const std::string f =
      write_scratch("dare_unreachable.json", R"({"A": [[2, 0], [0, 0.5]], "B": [[0], [1]],
                                  "Q": [[1, 0], [0, 1]], "R": [[1]]})");
  const CliResult r = run_cli({"dare", f});
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(r.out.empty());
  EXPECT_EQ(r.err.rfind("error: no stabilising solution", 0), 0u) << r.err;
}

TEST(DareVerb, InvalidProblemExits2) {
  const std::string f =
      write_scratch("dare_bad.json", R"({"A": [[1]], "B": [[1]], "Q": [[1]], "R": [[1, 0]]})");
  const CliResult r = run_cli({"dare", f});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find("R must be"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace maglev::app::test
