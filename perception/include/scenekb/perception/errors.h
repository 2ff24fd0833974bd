// Errors of perception: typed, and they say which file.
#pragma once

#include <stdexcept>
#include <string>

namespace scenekb::perception {

/// An input (a cloud, an image, a model file) that cannot be read or used. what() starts with
/// the path when there is one.
class PerceptionError : public std::runtime_error {
 public:
  PerceptionError(const std::string& path, const std::string& message)
      : std::runtime_error(path.empty() ? message : path + ": " + message), path_(path) {}
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace scenekb::perception
