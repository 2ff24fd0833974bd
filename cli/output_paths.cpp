#include "output_paths.h"

#include <filesystem>
#include <system_error>

namespace scenekb::cli {

namespace {

// `path` with its links resolved as far as they exist, or, where that fails (a directory on
// the way that cannot be read), made absolute and normal as written.
std::filesystem::path resolved(const std::string& path) {
  std::error_code ec;
  std::filesystem::path out = std::filesystem::weakly_canonical(path, ec);
  if (!ec) return out;
  out = std::filesystem::absolute(path, ec);
  return (ec ? std::filesystem::path(path) : out).lexically_normal();
}

}  // namespace

bool same_file(const std::string& output, const std::string& input) {
  if (output.empty() || input.empty()) return false;
  std::error_code ec;
  if (std::filesystem::equivalent(output, input, ec)) return true;
  return resolved(output) == resolved(input);
}

std::string output_problem(const std::string& output) {
  if (output.empty()) return {};
  std::error_code ec;
  if (std::filesystem::is_directory(output, ec)) return "names a directory";
  const std::filesystem::path dir = std::filesystem::absolute(output, ec).parent_path();
  if (ec) return "cannot be made absolute: " + ec.message();
  if (!std::filesystem::exists(dir, ec))
    return "names a file in " + dir.string() + ", which does not exist";
  if (!std::filesystem::is_directory(dir, ec))
    return "names a file in " + dir.string() + ", which is not a directory";
  return {};
}

std::string output_directory_problem(const std::string& dir) {
  std::error_code ec;
  if (std::filesystem::exists(dir, ec)) {
    return std::filesystem::is_directory(dir, ec) ? std::string() : "is not a directory";
  }
  std::filesystem::create_directories(dir, ec);
  return ec ? "cannot be made: " + ec.message() : std::string();
}

}  // namespace scenekb::cli
