// The program as a whole (INTERFACES.md, "Exit codes and errors"), run as a user runs it.
#include <gtest/gtest.h>

#include "app/test/run_program.h"

namespace maglev::test {
namespace {

// One `error: ...` line on stderr, nothing on stdout, exit 2.
void expect_usage_error(const ProgramResult& r) {
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.signal, 0);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line: " << r.err;
}

TEST(Program, HelpListsTheVerbsAndExitsZero) {
  const auto r = run_maglev({"--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("Usage"), std::string::npos);
}

TEST(Program, NoVerbIsAnError) { expect_usage_error(run_maglev({})); }

TEST(Program, UnknownVerbIsAnError) { expect_usage_error(run_maglev({"frobnicate"})); }

TEST(Program, UnknownOptionIsAnError) { expect_usage_error(run_maglev({"--frobnicate"})); }

TEST(Program, AbsurdlyLongArgumentIsAnError) {
  expect_usage_error(run_maglev({std::string(100000, 'x')}));
}

}  // namespace
}  // namespace maglev::test
