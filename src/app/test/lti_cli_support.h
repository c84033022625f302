#pragma once
// Running the built program as a user would, for the CLI tests of c2d, freqresp and lsim.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>

namespace maglev::app::test {

struct ProgramRun {
  int code = -1;          ///< exit code (-1 if killed by a signal)
  bool signaled = false;  ///< crashed (or was killed by the time limit)
  std::string out, err;
};

inline std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Runs `maglev args...` with a 60 s limit (a hang fails the test as a non-zero code).
inline ProgramRun run_maglev(std::initializer_list<std::string> args) {
  const std::string dir = ::testing::TempDir();
  const std::string tag = std::to_string(::getpid()) + "_" +
                          ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const std::string out = dir + "/maglev_out_" + tag, err = dir + "/maglev_err_" + tag;
  std::string cmd = "timeout -s KILL 60 " + quote(MAGLEV_BINARY);
  // appends, not "x" + std::string chains: GCC 12's -Wrestrict misfires on those
  for (const auto& a : args) cmd.append(" ").append(quote(a));
  cmd.append(" >").append(quote(out)).append(" 2>").append(quote(err));
  const int status = std::system(cmd.c_str());
  ProgramRun r;
  if (WIFEXITED(status)) {
    r.code = WEXITSTATUS(status);
    r.signaled = r.code == 137 || r.code > 128;  // timeout -s KILL / a signal in the child
  } else {
    r.signaled = true;
  }
  r.out = slurp(out);
  r.err = slurp(err);
  std::remove(out.c_str());
  std::remove(err.c_str());
  return r;
}

inline std::string lti_data(const std::string& name) {
  return std::string(MAGLEV_TEST_DATA) + "/lti/" + name;
}

/// The error contract of INTERFACES.md: exit 2, nothing on stdout, exactly one line on stderr
/// starting "error: " and containing `needle` (what) and `where` (file, option, row/column).
inline void expect_invalid(const ProgramRun& r, const std::string& needle,
                           const std::string& where) {
  EXPECT_FALSE(r.signaled);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(r.out, "");
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line: " << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(where), std::string::npos) << r.err;
}

}  // namespace maglev::app::test
