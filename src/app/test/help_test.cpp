// --help of every verb (issue 17, item 5): what it prints, its exit codes, numbers shown as
// NUMBER/INT, and the README's verb table listing every option the verb registers.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "app/test/run_program.h"

namespace {

using maglev::test::run_maglev;

std::vector<std::string> verbs_from_main_help() {
  const auto r = run_maglev({"--help"});
  EXPECT_EQ(r.exit_code, 0);
  std::vector<std::string> verbs;
  std::istringstream in(r.out);
  std::string line;
  bool in_subcommands = false;
  while (std::getline(in, line)) {
    if (line.rfind("Subcommands:", 0) == 0) {
      in_subcommands = true;
      continue;
    }
    std::smatch m;
    if (in_subcommands && std::regex_search(line, m, std::regex(R"(^  ([a-z0-9-]+)\s)")))
      verbs.push_back(m[1]);
  }
  return verbs;
}

// The long options of `maglev verb --help` (without --help).
std::set<std::string> options_of(const std::string& verb, std::string* help = nullptr) {
  const auto r = run_maglev({verb, "--help"});
  EXPECT_EQ(r.exit_code, 0) << verb;
  if (help) *help = r.out;
  std::set<std::string> opts;
  std::istringstream in(r.out);
  std::string line;
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_search(line, m, std::regex(R"(^\s+(?:-\w,)?(--[a-z0-9-]+))")) &&
        m[1] != "--help")
      opts.insert(m[1]);
  }
  return opts;
}

std::string readme() {
  std::ifstream in(std::string(MAGLEV_SOURCE_DIR) + "/README.md");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(Help, ReadmeVerbTableListsEveryOptionOfEveryVerb) {
  const std::string text = readme();
  const std::vector<std::string> verbs = verbs_from_main_help();
  ASSERT_GE(verbs.size(), 10u);
  for (const auto& verb : verbs) {
    // the verb's row: "| `maglev VERB ..." up to the end of the line
    const std::string start = "| `maglev " + verb + " ";
    const auto at = text.find(start);
    if (at == std::string::npos) {
      ADD_FAILURE() << "no row for " << verb << " in the README's verb table";
      continue;
    }
    const std::string row = text.substr(at, text.find('\n', at) - at);
    for (const auto& opt : options_of(verb))
      EXPECT_NE(row.find(opt), std::string::npos) << verb << ": " << opt << " not in " << row;
  }
}

TEST(Help, SaysWhatEachVerbPrintsAndItsExitCodes) {
  const std::vector<std::string> verbs = verbs_from_main_help();
  ASSERT_GE(verbs.size(), 10u);
  for (const auto& verb : verbs) {
    std::string help;
    options_of(verb, &help);
    // what it prints on stdout, or what it writes into its directory
    EXPECT_TRUE(help.find("Prints ") != std::string::npos ||
                help.find("Writes ") != std::string::npos)
        << verb << ":\n"
        << help;
    EXPECT_NE(help.find("Exit codes: 0 done"), std::string::npos) << verb << ":\n" << help;
    // numbers are NUMBER or INT, never CLI11's TEXT or FLOAT
    std::istringstream in(help);
    std::string line;
    while (std::getline(in, line)) {
      EXPECT_EQ(line.find(" FLOAT"), std::string::npos) << verb << ": " << line;
      if (std::regex_search(
              line,
              std::regex(R"(--(ts|prewarp|tol|gmax|seconds|repeat|nmeas|ncon|priority|cpu)\b)"))) {
        EXPECT_EQ(line.find(" TEXT"), std::string::npos) << verb << ": " << line;
      }
    }
  }
  std::string hinfsyn;
  options_of("hinfsyn", &hinfsyn);
  EXPECT_NE(hinfsyn.find("discrete"), std::string::npos) << hinfsyn;
  std::string run;
  const auto run_options = options_of("run", &run);
  for (const char* opt :
       {"--controller", "--priority", "--cpu", "--no-mlock", "--tolerate-overruns"})
    EXPECT_TRUE(run_options.count(opt)) << opt;
}

}  // namespace
