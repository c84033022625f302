#include <gtest/gtest.h>

#include <string>

#include "core/errors.h"
#include "lti/state_space.h"
#include "lti/system_json.h"

namespace maglev::lti {
namespace {

StateSpace parse(const std::string& text) { return system_from_json(parse_json(text, "t"), "t"); }

void expect_refused(const std::string& text, const std::string& fragment) {
  try {
    parse(text);
    FAIL() << "accepted: " << text;
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(SystemJson, ReadsTheInterfacesExample) {
  // INTERFACES.md, "A linear system".
  const auto sys = parse(R"({"A": [[-1, 2], [0, -3]], "B": [[1], [0]], "C": [[1, 0]],
                             "D": [[0]], "Ts": 0})");
  EXPECT_EQ(sys.nx(), 2);
  EXPECT_EQ(sys.nu(), 1);
  EXPECT_EQ(sys.ny(), 1);
  EXPECT_FALSE(sys.is_discrete());
  EXPECT_EQ(sys.A()(0, 1), 2.0);
}

TEST(SystemJson, StaticGainWithNoStates) {
  const auto sys = parse(R"({"A": [], "B": [], "C": [], "D": [[1, 2, 3], [4, 5, 6]]})");
  EXPECT_EQ(sys.nx(), 0);
  EXPECT_EQ(sys.nu(), 3);
  EXPECT_EQ(sys.ny(), 2);
}

TEST(SystemJson, DiscreteTimeAndRoundTrip) {
  const auto sys = parse(R"({"A": [[0.5]], "B": [[0.1]], "C": [[3]], "D": [[0]], "Ts": 0.001})");
  EXPECT_TRUE(sys.is_discrete());
  const auto back = system_from_json(parse_json(dump_json(system_to_json(sys)), "t"), "t");
  EXPECT_EQ(back.Ts(), 0.001);
  EXPECT_EQ(back.A()(0, 0), 0.5);
}

TEST(SystemJson, ErrorsNameTheKey) {
  expect_refused(R"({"A": [[1]], "B": [[1]], "C": [[1]]})", "missing key \"D\"");
  expect_refused(R"({"A": [[1, 0]], "B": [[1]], "C": [[1]], "D": [[0]]})", "A is 1x2");
  expect_refused(R"({"A": [[1]], "B": [[1], [2]], "C": [[1]], "D": [[0]]})", "B has 2 rows");
  expect_refused(R"({"A": [[1]], "B": [[1]], "C": [[1, 2]], "D": [[0]]})", "C has 2 columns");
  expect_refused(R"({"A": [[1]], "B": [[1]], "C": [[1]], "D": [[0, 1]]})", "D is 1x2");
  expect_refused(R"({"A": [[1]], "B": [[1]], "C": [[1]], "D": [[0]], "Ts": -1})", "Ts");
  expect_refused(R"({"A": [[1]], "B": [[1]], "C": [[1]], "D": [[0]], "X": 1})", "unknown key");
  expect_refused(R"([1, 2])", "must be a JSON object");
  expect_refused(R"({"A": [[1e999]], "B": [[1]], "C": [[1]], "D": [[0]]})", "");
}

TEST(StateSpace, ConstructorRejectsNonFinite) {
  Matrix A(1, 1);
  A << std::nan("");
  EXPECT_THROW(StateSpace(A, Matrix::Ones(1, 1), Matrix::Ones(1, 1), Matrix::Zero(1, 1)),
               InvalidInput);
}

}  // namespace
}  // namespace maglev::lti
