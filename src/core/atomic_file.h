#pragma once
/// @file Files that appear whole or not at all (INTERFACES.md): write to a temporary name in the
/// same directory, flush, then rename over the target.
#include <string>
#include <string_view>

namespace maglev {

/// Writes `content` to `path` atomically; InvalidInput naming the path when it cannot.
void write_file_atomic(const std::string& path, std::string_view content);

/// Creates `dir` and its parents if needed; InvalidInput naming it when it cannot.
void ensure_directory(const std::string& dir);

}  // namespace maglev
