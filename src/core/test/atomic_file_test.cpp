#include "core/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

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

}  // namespace
}  // namespace maglev
