// Reading an input file whole, refusing what cannot be one: directories, files over a size
// limit, endless devices (/dev/zero). Internal to scenekb::rules and its command line.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

namespace scenekb::rules::internal {

struct FileText {
  std::optional<std::string> text;  // absent on error
  std::string error;                // why, e.g. "is a directory", "No such file or directory"
};

/// Reads `path` if it is a regular file, a pipe or a character device, up to `limit` bytes;
/// more than that is an error, not a truncation (so /dev/zero ends with one).
FileText read_file(const std::string& path, std::size_t limit);

}  // namespace scenekb::rules::internal
