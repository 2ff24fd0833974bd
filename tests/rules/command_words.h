// Splitting a command line the way a shell would for the golden and documentation tests:
// words separated by blanks, 'single quotes' group words and are removed.
#pragma once

#include <string>
#include <vector>

namespace scenekb::testing {

inline std::vector<std::string> command_words(const std::string& line) {
  std::vector<std::string> out;
  std::string word;
  bool quoted = false;
  bool any = false;  // a word has begun (possibly an empty quoted one)
  for (char c : line) {
    if (c == '\'') {
      quoted = !quoted;
      any = true;
    } else if (!quoted && (c == ' ' || c == '\t' || c == '\n' || c == '\r')) {
      if (any) out.push_back(word);
      word.clear();
      any = false;
    } else {
      word += c;
      any = true;
    }
  }
  if (any) out.push_back(word);
  return out;
}

}  // namespace scenekb::testing
