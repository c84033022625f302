// `maglev care` against the contract of INTERFACES.md: the published cases of tests/data/care
// (X to 1e-8 as run-cases asks), the output keys, --repeat, exit 3 with the named reason, and
// exit 2 with nothing on stdout for every kind of invalid problem.
#include <gtest/gtest.h>

#include <filesystem>

#include "app/test/run_cli.h"
#include "core/json_io.h"

namespace maglev::app::test {
namespace {

constexpr double kPublishedTol = 1e-8;  // run-cases' criterion for the stabilising X

TEST(CareVerb, PublishedCasesAndOutputKeys) {
  int cases = 0;
  for (const auto& e :
       std::filesystem::directory_iterator(std::filesystem::path(MAGLEV_TEST_DATA) / "care")) {
    SCOPED_TRACE(e.path().string());
    const CliResult r = run_cli({"care", (e.path() / "problem.json").string()});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
    const Json j = parse_json(r.out, "stdout");
    const Json x = read_json_file((e.path() / "expected.json").string());
    const Matrix X = matrix_from_json(j.at("X"), "X"), X0 = matrix_from_json(x.at("X"), "X");
    EXPECT_LT((X - X0).norm() / X0.norm(), kPublishedTol);
    EXPECT_TRUE(j.at("K").is_array());
    ASSERT_EQ(j.at("closed_loop_poles").size(), static_cast<std::size_t>(X.rows()));
    for (const auto& p : j.at("closed_loop_poles")) EXPECT_LT(p.at(0).get<double>(), 0.0);
    EXPECT_LT(j.at("relative_residual").get<double>(), 1e-12);
    EXPECT_EQ(j.at("timing").at("repeats").get<int>(), 1);
    EXPECT_GE(j.at("timing").at("median_s").get<double>(), 0.0);
    ++cases;
  }
  EXPECT_GE(cases, 7);
}

TEST(CareVerb, RepeatReportsTheCount) {
  const CliResult r =
      run_cli({"care", std::string(MAGLEV_TEST_DATA) + "/care/slicot_sb02md/problem.json",
               "--repeat", "5"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(parse_json(r.out, "stdout").at("timing").at("repeats").get<int>(), 5);
  EXPECT_EQ(run_cli({"care", std::string(MAGLEV_TEST_DATA) + "/care/slicot_sb02md/problem.json",
                     "--repeat", "0"})
                .code,
            2);
}

TEST(CareVerb, NoStabilisingSolutionExits3WithTheReason) {
  // A = diag(1, −1), B = [0; 1]: the unstable mode cannot be reached.
  const std::string f = write_scratch(
      "unreachable.json", R"({"A": [[1, 0], [0, -1]], "B": [[0], [1]], "Q": [[1, 0], [0, 1]],
                             "R": [[1]]})");
  const CliResult r = run_cli({"care", f});
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(r.out.empty());
  EXPECT_EQ(r.err.rfind("error: no stabilising solution", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  // An uncontrolled, unweighted rotation: eigenvalues on the imaginary axis.
  const std::string g =
      write_scratch("axis.json", R"({"A": [[0, 1, 0], [-1, 0, 0], [0, 0, -1]], "B": [[0], [0], [1]],
                       "Q": [[0, 0, 0], [0, 0, 0], [0, 0, 1]], "R": [[1]]})");
  const CliResult ra = run_cli({"care", g});
  EXPECT_EQ(ra.code, 3);
  EXPECT_NE(ra.err.find("imaginary axis"), std::string::npos) << ra.err;
}

struct BadCase {
  const char* name;
  const char* json;
  const char* message;  // a piece of the one-line error
};

TEST(CareVerb, InvalidProblemsExit2NamingTheCause) {
  const BadCase cases[] = {
      {"missing", R"({"A": [[1]], "B": [[1]], "Q": [[1]]})", "missing key R"},
      {"unknown", R"({"A": [[1]], "B": [[1]], "Q": [[1]], "R": [[1]], "Z": 1})",
       "unknown key \"Z\""},
      {"shape", R"({"A": [[1]], "B": [[1]], "Q": [[1, 0], [0, 1]], "R": [[1]]})", "Q must be 1x1"},
      {"bshape", R"({"A": [[1, 0], [0, 1]], "B": [[1]], "Q": [[1, 0], [0, 1]], "R": [[1]]})",
       "B must be 2x1"},
      {"sshape", R"({"A": [[1]], "B": [[1]], "Q": [[1]], "R": [[1]], "S": [[1, 2]]})",
       "S must be 1x1"},
      {"asym", R"({"A": [[1, 0], [0, 1]], "B": [[1], [1]], "Q": [[1, 0.5], [0, 1]], "R": [[1]]})",
       "Q is not symmetric"},
      {"rasym", R"({"A": [[1]], "B": [[1, 0]], "Q": [[1]], "R": [[1, 0.5], [0, 1]]})",
       "R is not symmetric"},
      {"nan", R"({"A": [[NaN]], "B": [[1]], "Q": [[1]], "R": [[1]]})", "invalid JSON"},
      {"string", R"({"A": [["x"]], "B": [[1]], "Q": [[1]], "R": [[1]]})", "A"},
      {"ragged", R"({"A": [[1, 2], [3]], "B": [[1], [1]], "Q": [[1, 0], [0, 1]], "R": [[1]]})",
       "row 1"},
      {"notobject", R"([1, 2, 3])", "JSON object"},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.name);
    const CliResult r = run_cli({"care", write_scratch(std::string(c.name) + ".json", c.json)});
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  const CliResult nofile = run_cli({"care", "/nonexistent/problem.json"});
  EXPECT_EQ(nofile.code, 2);
  EXPECT_TRUE(nofile.out.empty());
}

}  // namespace
}  // namespace maglev::app::test
