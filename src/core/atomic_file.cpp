#include "core/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "core/errors.h"

namespace maglev {

namespace fs = std::filesystem;

void write_file_atomic(const std::string& path, std::string_view content) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InvalidInput("cannot write file, " + path);
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw InvalidInput("cannot write file (disk full?), " + path);
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw InvalidInput("cannot rename temporary file into place (" + ec.message() + "), " + path);
  }
}

void ensure_directory(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw InvalidInput("cannot create directory (" + ec.message() + "), " + dir);
}

StagedDirectory::StagedDirectory(const std::string& target, const std::string& marker,
                                 const std::string& where)
    : shown_(where + " " + target) {
  std::error_code ec;
  fs::path t = fs::absolute(target, ec).lexically_normal();
  if (!t.has_filename()) t = t.parent_path();  // "out/" is "out"
  if (ec || target.empty() || t == t.parent_path())
    throw InvalidInput("not a directory that can be replaced, " + shown_);
  target_ = t.string();
  const fs::file_status st = fs::status(t, ec);
  if (fs::exists(st)) {
    if (!fs::is_directory(st)) throw InvalidInput("exists and is not a directory, " + shown_);
    const fs::path inside = fs::current_path(ec).lexically_relative(fs::canonical(t, ec));
    if (!ec && !inside.empty() && *inside.begin() != "..")
      throw InvalidInput("is the current directory or contains it, not replaced, " + shown_);
    if (!fs::is_empty(t, ec) && !fs::exists(t / marker))
      throw InvalidInput("is a directory with files and no " + marker +
                         " (not an output of maglev), not replaced, " + shown_);
  }
  const fs::path parent = t.parent_path();
  for (fs::path p = parent; !fs::exists(p, ec) && p != p.parent_path(); p = p.parent_path())
    created_parents_.push_back(p.string());
  fs::create_directories(parent, ec);
  if (ec || !fs::is_directory(parent)) {
    const std::string why = ec ? ec.message() : "not a directory";
    discard();
    throw InvalidInput("cannot create the parent directory " + parent.string() + " (" + why +
                       "), " + shown_);
  }
  staging_ =
      (parent / ("." + t.filename().string() + ".partial." + std::to_string(::getpid()))).string();
  fs::remove_all(staging_, ec);  // a leftover of an earlier process with this id
  if (::mkdir(staging_.c_str(), 0777) != 0) {
    const std::string why = std::strerror(errno);
    staging_.clear();
    discard();
    throw InvalidInput("cannot write in the parent directory " + parent.string() + " (" + why +
                       "), " + shown_);
  }
}

StagedDirectory::~StagedDirectory() {
  if (!committed_) discard();
}

void StagedDirectory::discard() noexcept {
  std::error_code ec;
  if (!staging_.empty()) fs::remove_all(staging_, ec);
  for (const std::string& p : created_parents_) fs::remove(p, ec);  // only while empty
}

void StagedDirectory::commit() {
  if (committed_) return;
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(target_, ec))) {
    if (std::rename(staging_.c_str(), target_.c_str()) != 0)
      throw InvalidInput(std::string("cannot put the output in place (") + std::strerror(errno) +
                         "), " + shown_);
    committed_ = true;
    return;
  }
  // One step: the old output and the new one change places, then the old one (now at the
  // staging name) is removed.
  if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) == 0) {
    committed_ = true;
    fs::remove_all(staging_, ec);
    return;
  }
  if (errno != EINVAL && errno != ENOSYS && errno != ENOTSUP)
    throw InvalidInput(std::string("cannot put the output in place (") + std::strerror(errno) +
                       "), " + shown_);
  // A file system without the exchange: two renames, the old output moved aside first.
  const std::string old = staging_ + ".old";
  if (std::rename(target_.c_str(), old.c_str()) != 0)
    throw InvalidInput(std::string("cannot move the old output aside (") + std::strerror(errno) +
                       "), " + shown_);
  if (std::rename(staging_.c_str(), target_.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::rename(old.c_str(), target_.c_str());
    throw InvalidInput("cannot put the output in place (" + why + "), " + shown_);
  }
  committed_ = true;
  fs::remove_all(old, ec);
}

}  // namespace maglev
