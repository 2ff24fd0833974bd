#include "yaml_text.h"

#include <algorithm>
#include <cstdio>

#include "scenekb/engine/syntax.h"

namespace scenekb::rules::internal {

namespace {

// YAML allows no C0 control but tab, LF and CR, and no DEL. (It disallows the C1 controls and
// U+FFFE/U+FFFF too; those pass, since yaml-cpp reads them as they are and the rule language
// writes them unescaped.) All of these are single bytes, and no byte of a multi-byte UTF-8
// character is below 0x80, so the check is bytewise.
bool allowed(unsigned char c) {
  return c == '\t' || c == '\n' || c == '\r' || (c >= 0x20 && c != 0x7F);
}

void report(const std::string& path, std::string_view text, std::size_t at,
            const std::string& message, Diagnostics& diagnostics) {
  const std::size_t line_start = at == 0 ? std::string_view::npos : text.rfind('\n', at - 1);
  const std::size_t column0 = line_start == std::string_view::npos ? at : at - line_start - 1;
  const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(at), '\n');
  diagnostics.error({path, static_cast<int>(line), static_cast<int>(column0) + 1}, message);
}

}  // namespace

bool check_yaml_text(const std::string& path, std::string_view text, Diagnostics& diagnostics) {
  if (auto bad = engine::invalid_utf8_at(text)) {
    report(path, text, *bad, "the file is not UTF-8 text (a malformed byte here)", diagnostics);
    return false;
  }
  const auto bad = std::find_if(text.begin(), text.end(),
                                [](char c) { return !allowed(static_cast<unsigned char>(c)); });
  if (bad == text.end()) return true;
  char code[8];
  std::snprintf(code, sizeof code, "%02x", static_cast<unsigned>(static_cast<unsigned char>(*bad)));
  report(path, text, static_cast<std::size_t>(bad - text.begin()),
         std::string("a control character (0x") + code +
             ") that YAML does not allow; inside quotes write it as '\\x" + code + "'",
         diagnostics);
  return false;
}

}  // namespace scenekb::rules::internal
