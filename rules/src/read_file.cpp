#include "read_file.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

namespace scenekb::rules::internal {

FileText read_file(const std::string& path, std::size_t limit) {
  FileText out;
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    out.error = std::strerror(errno);
    return out;
  }
  if (S_ISDIR(st.st_mode)) {
    out.error = "is a directory, not a file";
    return out;
  }
  if (S_ISREG(st.st_mode) && static_cast<std::size_t>(st.st_size) > limit) {
    out.error = "is " + std::to_string(st.st_size) + " bytes, more than the limit of " +
                std::to_string(limit) + " (--max-input-bytes)";
    return out;
  }
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"),
                                                       &std::fclose);
  if (!file) {
    out.error = std::strerror(errno);
    return out;
  }
  std::string text;
  char buffer[1 << 16];
  while (true) {
    const std::size_t n = std::fread(buffer, 1, sizeof buffer, file.get());
    if (n > 0) {
      if (text.size() + n > limit) {
        out.error =
            "holds more than the limit of " + std::to_string(limit) + " bytes (--max-input-bytes)";
        return out;
      }
      text.append(buffer, n);
    }
    if (n < sizeof buffer) {
      if (std::ferror(file.get()) != 0) {
        out.error = std::strerror(errno);
        return out;
      }
      break;
    }
  }
  out.text = std::move(text);
  return out;
}

}  // namespace scenekb::rules::internal
