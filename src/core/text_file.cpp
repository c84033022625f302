#include "core/text_file.h"

#include <filesystem>
#include <fstream>

#include "core/errors.h"

namespace maglev {

std::string read_text_file(const std::string& path, std::size_t max_bytes) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InvalidInput("cannot read file (a directory), " + path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidInput("cannot read file, " + path);
  in.seekg(0, std::ios::end);
  const auto size = in.tellg();
  if (size < 0) throw InvalidInput("cannot read file (not a regular file?), " + path);
  if (static_cast<std::size_t>(size) > max_bytes)
    throw InvalidInput("file larger than " + std::to_string(max_bytes) + " bytes, " + path);
  in.seekg(0);
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), size);
  if (!in) throw InvalidInput("cannot read file, " + path);
  return text;
}

}  // namespace maglev
