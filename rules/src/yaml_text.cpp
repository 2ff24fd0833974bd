#include "scenekb/rules/yaml_text.h"

#include <algorithm>
#include <cstdio>

#include "scenekb/engine/syntax.h"

namespace scenekb::rules {

std::optional<TextFault> yaml_text_fault(std::string_view text) {
  auto allowed = [](char ch) {
    const auto c = static_cast<unsigned char>(ch);
    return c == '\t' || c == '\n' || c == '\r' || (c >= 0x20 && c != 0x7F);
  };
  // Every disallowed control is one byte below 0x80, which no byte of a multi-byte UTF-8
  // character is: the two scans are independent, and the earlier finding is the fault.
  const auto control = std::find_if_not(text.begin(), text.end(), allowed);
  const auto control_at = static_cast<std::size_t>(control - text.begin());
  const std::optional<std::size_t> malformed = engine::invalid_utf8_at(text.substr(0, control_at));
  if (!malformed && control == text.end()) return std::nullopt;
  TextFault f;
  f.offset = malformed ? *malformed : control_at;
  const std::size_t line_start =
      f.offset == 0 ? std::string_view::npos : text.rfind('\n', f.offset - 1);
  f.column = static_cast<int>(line_start == std::string_view::npos ? f.offset
                                                                   : f.offset - line_start - 1) +
             1;
  f.line = 1 + static_cast<int>(std::count(
                   text.begin(), text.begin() + static_cast<std::ptrdiff_t>(f.offset), '\n'));
  if (malformed) {
    f.message = "the file is not UTF-8 text (a malformed byte here)";
  } else {
    char code[3];  // two lowercase hex digits, as quote_symbol writes the escape
    std::snprintf(code, sizeof code, "%02x",
                  static_cast<unsigned>(static_cast<unsigned char>(*control)));
    f.message = std::string("a control character (0x") + code +
                ") that YAML does not allow; inside quotes write it as '\\x" + code + "'";
  }
  return f;
}

bool check_yaml_text(const std::string& path, std::string_view text, Diagnostics& diagnostics) {
  const std::optional<TextFault> fault = yaml_text_fault(text);
  if (!fault) return true;
  diagnostics.error({path, fault->line, fault->column}, fault->message);
  return false;
}

}  // namespace scenekb::rules
