// The text handed to yaml-cpp must be text YAML allows. yaml-cpp checks neither: it takes
// bytes that are not UTF-8, and inside a quoted scalar reads a NUL byte as some other
// character, so a fact written back would not be the fact that was read. Every YAML file the
// program reads (rule files, YAML facts files, model files) is checked here first, and the
// first offending byte is a located error.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "scenekb/rules/diagnostics.h"

namespace scenekb::rules {

/// The first byte of a YAML file that yaml-cpp would not read as written: one that is not
/// well-formed UTF-8, or a control character YAML does not allow (below U+0020 other than
/// tab, line feed and carriage return, or DEL; yaml-cpp misreads a NUL inside quotes). The
/// C1 controls and U+FFFE/U+FFFF, which YAML disallows too, pass: yaml-cpp reads them as
/// they are, and quote_symbol writes them so.
struct TextFault {
  std::size_t offset = 0;
  int line = 1;    // 1-based
  int column = 1;  // 1-based, in bytes
  std::string message;
};
[[nodiscard]] std::optional<TextFault> yaml_text_fault(std::string_view text);

/// False, with an error at its line and column in `diagnostics`, if `text` (the contents of
/// `path`) has a yaml_text_fault().
[[nodiscard]] bool check_yaml_text(const std::string& path, std::string_view text,
                                   Diagnostics& diagnostics);

}  // namespace scenekb::rules
