// A rule on one line: `clear: clear(?o) if in_scene(?o), not on(_, ?o)`.
#include <cctype>

#include "document.h"

namespace scenekb::rules::internal {

namespace {

// Where `s` has a comma outside parentheses and quotes, from `begin`; and, if `if_at` is given,
// where the first ` if ` outside them is (commas are then only counted after it).
std::vector<std::size_t> top_level_commas(const std::string& s, std::size_t* if_at) {
  std::vector<std::size_t> commas;
  int depth = 0;
  char quote = 0;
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
    } else if (if_at != nullptr && depth == 0 && *if_at == std::string::npos && c == 'i' && i > 0 &&
               s.compare(i, 3, "if ") == 0 && (s[i - 1] == ' ' || s[i - 1] == '\t')) {
      *if_at = i;
    } else if (depth == 0 && c == ',' && (if_at == nullptr || *if_at != std::string::npos)) {
      commas.push_back(i);
    }
  }
  return commas;
}

Text trimmed(const Text& t, std::size_t begin, std::size_t end) {
  const std::string& s = t.text;
  while (begin < end && std::isspace(static_cast<unsigned char>(s[begin])) != 0) ++begin;
  while (end > begin && std::isspace(static_cast<unsigned char>(s[end - 1])) != 0) --end;
  return t.slice(begin, end);
}

// The items of `t` from `begin` on, split at `commas` (ascending, all past `begin`).
std::vector<Text> items_between(const Text& t, std::size_t begin, std::vector<std::size_t> commas,
                                Diagnostics& diagnostics) {
  std::vector<Text> out;
  const std::string& s = t.text;
  commas.push_back(s.size());
  for (std::size_t end : commas) {
    Text c = trimmed(t, begin, end);
    if (c.text.empty()) {
      diagnostics.error(t.at(std::min(end, s.size() - 1)), "an empty item between commas");
    } else {
      out.push_back(std::move(c));
    }
    begin = end + 1;
  }
  return out;
}

}  // namespace

std::vector<Text> comma_items(const Text& t, Diagnostics& diagnostics) {
  std::vector<std::size_t> commas = top_level_commas(t.text, nullptr);
  if (commas.empty()) return {t};
  return items_between(t, 0, std::move(commas), diagnostics);
}

// `HEAD if CONDITION, CONDITION, ...`: the conditions are separated by the commas outside
// parentheses and quotes, each keeping its own position (for messages).
void one_line_rule(const Text& t, RuleDef& r, Diagnostics& diagnostics) {
  std::size_t if_at = std::string::npos;
  std::vector<std::size_t> commas = top_level_commas(t.text, &if_at);
  if (if_at == std::string::npos) {
    diagnostics.error(
        t.location,
        "a rule on one line is 'HEAD if CONDITIONS', e.g. clear(?o) if in_scene(?o), not "
        "on(_, ?o)",
        t.text.size());
    return;
  }
  r.then = trimmed(t, 0, if_at);
  for (Text& c : items_between(t, if_at + 2, std::move(commas), diagnostics)) {
    r.when.push_back(std::move(c));
  }
}

}  // namespace scenekb::rules::internal
