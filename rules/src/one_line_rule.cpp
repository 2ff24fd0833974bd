// A rule on one line: `clear: clear(?o) if in_scene(?o), not on(_, ?o)`.
#include <cctype>

#include "document.h"

namespace scenekb::rules::internal {

// `HEAD if CONDITION, CONDITION, ...`: the conditions are separated by the commas outside
// parentheses and quotes, each keeping its own position (for messages).
void one_line_rule(const Text& t, RuleDef& r, Diagnostics& diagnostics) {
  std::vector<std::size_t> commas;
  std::size_t if_at = std::string::npos;
  int depth = 0;
  char quote = 0;
  const std::string& s = t.text;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (quote != 0) {
      if (c == '\\') {
        ++i;
      } else if (c == quote) {
        quote = 0;
      }
      continue;
    }
    if (c == '\'' || c == '"') {
      quote = c;
    } else if (c == '(') {
      ++depth;
    } else if (c == ')') {
      --depth;
    } else if (depth == 0 && if_at == std::string::npos && c == 'i' && i > 0 &&
               s.compare(i, 3, "if ") == 0 && (s[i - 1] == ' ' || s[i - 1] == '\t')) {
      if_at = i;
    } else if (depth == 0 && c == ',' && if_at != std::string::npos) {
      commas.push_back(i);
    }
  }
  if (if_at == std::string::npos) {
    diagnostics.error(
        t.location,
        "a rule on one line is 'HEAD if CONDITIONS', e.g. clear(?o) if in_scene(?o), not "
        "on(_, ?o)",
        s.size());
    return;
  }
  const auto trimmed = [&](std::size_t begin, std::size_t end) {
    while (begin < end && std::isspace(static_cast<unsigned char>(s[begin])) != 0) ++begin;
    while (end > begin && std::isspace(static_cast<unsigned char>(s[end - 1])) != 0) --end;
    return t.slice(begin, end);
  };
  r.then = trimmed(0, if_at);
  std::size_t begin = if_at + 2;
  commas.push_back(s.size());
  for (std::size_t end : commas) {
    Text c = trimmed(begin, end);
    if (c.text.empty()) {
      diagnostics.error(t.at(std::min(end, s.size() - 1)), "an empty condition between commas");
    } else {
      r.when.push_back(std::move(c));
    }
    begin = end + 1;
  }
}

}  // namespace scenekb::rules::internal
