// Errors of perception's inputs: an rules::InputError (the one type for every file the
// program reads) that names the file.
#pragma once

#include <string>

#include "scenekb/rules/diagnostics.h"

namespace scenekb::perception {

/// An input (a cloud, an image, a mesh, a model or template file) that cannot be read or
/// used: what() is "path: error: message", or the file's located diagnostics.
class PerceptionError : public rules::InputError {
 public:
  /// The file as a whole, or a binary format without lines.
  PerceptionError(const std::string& path, const std::string& message)
      : rules::InputError(engine::SourceLocation{path, 0, 0}, message), path_(path) {}
  /// One finding at a line of a text file (a PCD or PLY header's, say).
  PerceptionError(const engine::SourceLocation& at, const std::string& message)
      : rules::InputError(at, message), path_(at.file) {}
  /// A text file's located findings (a model file's).
  PerceptionError(const std::string& path, rules::Diagnostics diagnostics,
                  rules::SourceTexts sources)
      : rules::InputError(std::move(diagnostics), std::move(sources)), path_(path) {}
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace scenekb::perception
