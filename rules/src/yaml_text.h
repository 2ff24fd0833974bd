// The text handed to yaml-cpp must be text YAML allows. yaml-cpp checks neither: it takes
// bytes that are not UTF-8, and inside a quoted scalar reads a NUL byte as some other
// character, so a fact written back would not be the fact that was read. Rule files and YAML
// facts files are checked here first, and the first offending byte is a located error.
#pragma once

#include <string>
#include <string_view>

#include "scenekb/rules/diagnostics.h"

namespace scenekb::rules::internal {

/// False, with an error at its line and column, if `text` has a byte yaml-cpp would not read
/// as written (engine::yaml_text_fault: not UTF-8, or a control character other than tab,
/// line feed and carriage return); the first such byte is the one reported.
[[nodiscard]] bool check_yaml_text(const std::string& path, std::string_view text,
                                   Diagnostics& diagnostics);

}  // namespace scenekb::rules::internal
