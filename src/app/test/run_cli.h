#pragma once
// Runs the built program (MAGLEV_BINARY) with arguments and captures exit code, stdout, stderr.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace maglev::app::test {

struct CliResult {
  int code = -1;
  std::string out, err;
};

inline std::string read_all(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

inline std::filesystem::path scratch_dir() {
  const auto d =
      std::filesystem::temp_directory_path() / ("maglev_cli_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

/// `args` are passed through a shell with single quotes (the test's own paths only).
inline CliResult run_cli(const std::vector<std::string>& args) {
  const auto dir = scratch_dir();
  const auto out = dir / "stdout.txt", err = dir / "stderr.txt";
  std::string cmd = std::string("'") + MAGLEV_BINARY + "'";
  for (const auto& a : args) cmd += " '" + a + "'";
  cmd += " >'" + out.string() + "' 2>'" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_all(out);
  r.err = read_all(err);
  return r;
}

inline std::string write_scratch(const std::string& name, const std::string& content) {
  const auto p = scratch_dir() / name;
  std::ofstream(p) << content;
  return p.string();
}

}  // namespace maglev::app::test
