#include "core/atomic_file.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/errors.h"

namespace maglev {
namespace {

namespace fs = std::filesystem;

TEST(AtomicFile, WritesWholeContentAndLeavesNoTemporary) {
  const fs::path dir = fs::temp_directory_path() / "maglev_atomic_test";
  fs::remove_all(dir);
  ensure_directory(dir.string());
  const std::string path = (dir / "out.json").string();
  write_file_atomic(path, "first");
  write_file_atomic(path, "second, longer content");
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), "second, longer content");
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1);  // no "out.json.tmp.*" left behind
  fs::remove_all(dir);
}

TEST(AtomicFile, UnwritableDirectoryIsAnInvalidInputNamingThePath) {
  EXPECT_THROW(write_file_atomic("/nonexistent/dir/out.json", "x"), InvalidInput);
}

std::vector<std::string> names(const fs::path& dir) {
  std::vector<std::string> n;
  for (const auto& e : fs::directory_iterator(dir)) n.push_back(e.path().filename().string());
  std::sort(n.begin(), n.end());
  return n;
}

// Committed: the target holds exactly the new files, created with its missing parents; nothing
// else is left beside it.
TEST(StagedDirectory, CommitCreatesTheTargetWithItsParents) {
  const fs::path root = fs::temp_directory_path() / "maglev_staged_create";
  fs::remove_all(root);
  fs::create_directories(root);
  {
    StagedDirectory d((root / "a/b/out").string(), "mark");
    write_file_atomic(d.path() + "/mark", "new");
    d.commit();
  }
  EXPECT_EQ(names(root / "a/b"), std::vector<std::string>{"out"});
  EXPECT_EQ(names(root / "a/b/out"), std::vector<std::string>{"mark"});
  fs::remove_all(root);
}

// Committed over an earlier output: replaced whole, no old file survives.
TEST(StagedDirectory, CommitReplacesAnEarlierOutputWhole) {
  const fs::path root = fs::temp_directory_path() / "maglev_staged_replace";
  fs::remove_all(root);
  fs::create_directories(root / "out/sub");
  std::ofstream(root / "out/mark") << "old";
  std::ofstream(root / "out/sub/stale") << "old";
  {
    StagedDirectory d((root / "out/").string(), "mark");  // a trailing slash names the same
    write_file_atomic(d.path() + "/mark", "new");
    d.commit();
  }
  EXPECT_EQ(names(root), std::vector<std::string>{"out"});
  EXPECT_EQ(names(root / "out"), std::vector<std::string>{"mark"});
  fs::remove_all(root);
}

// Not committed (an error or a signal): the earlier output untouched, an absent target still
// absent, the staging directory and the parents it created gone.
TEST(StagedDirectory, WithoutCommitEverythingIsAsItWas) {
  const fs::path root = fs::temp_directory_path() / "maglev_staged_abort";
  fs::remove_all(root);
  fs::create_directories(root / "old");
  std::ofstream(root / "old/mark") << "old";
  {
    StagedDirectory d((root / "old").string(), "mark");
    write_file_atomic(d.path() + "/mark", "new");
    StagedDirectory e((root / "x/y/new").string(), "mark");
    write_file_atomic(e.path() + "/mark", "new");
  }
  EXPECT_EQ(names(root), std::vector<std::string>{"old"});
  std::ifstream in(root / "old/mark");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "old");
  fs::remove_all(root);
}

// Refused at once: an existing file, a directory with files and no marker, the current
// directory, a parent that is a file; nothing is created.
TEST(StagedDirectory, RefusesTargetsItMustNotReplace) {
  const fs::path root = fs::temp_directory_path() / "maglev_staged_refuse";
  fs::remove_all(root);
  fs::create_directories(root / "mine");
  std::ofstream(root / "mine/notes") << "a user's file";
  std::ofstream(root / "file") << "x";
  const auto message = [](const std::string& target) {
    try {
      StagedDirectory d(target, "mark");
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::string file = (root / "file").string(), mine = (root / "mine").string();
  EXPECT_EQ(message(file), "exists and is not a directory, --out " + file);
  EXPECT_EQ(message(mine),
            "is a directory with files and no mark (not an output of maglev), not replaced, "
            "--out " +
                mine);
  EXPECT_EQ(message("."), "is the current directory or contains it, not replaced, --out .");
  EXPECT_EQ(message(file + "/sub").rfind("cannot create the parent directory " + file, 0), 0u);
  EXPECT_EQ(names(root), (std::vector<std::string>{"file", "mine"}));
  fs::remove_all(root);
}

}  // namespace
}  // namespace maglev
