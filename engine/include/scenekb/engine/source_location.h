// Where a rule or a part of one came from, so that errors and explanations can point at it.
#pragma once

#include <string>

namespace scenekb::engine {

/// A position in a source file. Rules built in C++ have an empty location; a rule loader fills it
/// in so that diagnostics and `explain` can print `file:line:col`. Lines and columns count from 1;
/// 0 means unknown.
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;

  [[nodiscard]] bool known() const { return !file.empty() || line > 0; }
  /// `file:line:col`, `file:line` or `file`, as much as is known; empty when nothing is.
  [[nodiscard]] std::string to_string() const;
};

}  // namespace scenekb::engine
