#pragma once
/// @file Files and directories that appear whole or not at all (INTERFACES.md). A file: written to
/// a temporary name in the same directory, flushed, then renamed over the target. A directory:
/// filled as a temporary sibling and put in place of the target in one step at the end
/// (StagedDirectory).
#include <string>
#include <string_view>
#include <vector>

namespace maglev {

/// Writes `content` to `path` atomically; InvalidInput naming the path when it cannot.
void write_file_atomic(const std::string& path, std::string_view content);

/// Creates `dir` and its parents if needed; InvalidInput naming it when it cannot.
void ensure_directory(const std::string& dir);

/// An output directory that appears whole or not at all. The constructor checks the target at
/// once, before any computation, and creates the staging directory, a hidden sibling
/// `.NAME.partial.PID`; the caller writes into path() and calls commit() at the end, which puts
/// the staging directory in the target's place (an atomic exchange with an existing target,
/// whose old content is then removed, so no file of an earlier output survives). Destroyed
/// without commit() (an error, an interruption), it removes the staging directory and the
/// parents it created: the target is as it was, absent or the old one untouched.
///
/// The target is refused (InvalidInput "what, `where` DIR") when it exists and is not a
/// directory; when it is a directory that is not empty and holds no `marker` (not an output of
/// this program: it is never replaced); when it is the current directory or one of its parents;
/// and when its parent cannot be created or written.
class StagedDirectory {
 public:
  StagedDirectory(const std::string& target, const std::string& marker,
                  const std::string& where = "--out");
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  /// Where the files go until commit().
  const std::string& path() const { return staging_; }
  /// Puts the staging directory in place of the target; InvalidInput naming it when it cannot
  /// (the target is then as it was).
  void commit();

 private:
  void discard() noexcept;
  std::string target_, shown_, staging_;
  std::vector<std::string> created_parents_;  ///< innermost first
  bool committed_ = false;
};

}  // namespace maglev
