#pragma once
/// @file Reading a whole input file into memory with a size limit: the one place every reader
/// (JSON, CSV, TOML) gets its text from, so that they all refuse the same things the same way.
#include <cstddef>
#include <string>

namespace maglev {

/// The bytes of the regular file at `path`. InvalidInput, naming the path, when the file cannot
/// be opened or read, is not a regular file (a directory, a pipe without size), or is larger than
/// `max_bytes` (checked before reading, so an enormous file costs nothing).
std::string read_text_file(const std::string& path, std::size_t max_bytes);

}  // namespace maglev
