// Option checks the study tools share, for CLI11.
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdlib>
#include <string>

namespace scenekb::perception::bench {

/// A count or seed in decimal digits. CLI11 reads integers in base 0, where 010 is 8 and 09
/// an error; this strips the leading zeros first, so that 010 is 10.
inline CLI::Validator decimal() {
  return {[](std::string& text) -> std::string {
            if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos)
              return "expects decimal digits, not '" + text + "'";
            text.erase(0, std::min(text.find_first_not_of('0'), text.size() - 1));
            return {};
          },
          "DIGITS"};
}

/// A finite number (CLI11's ranges let NaN through).
inline CLI::Validator finite() {
  return {[](std::string& text) -> std::string {
            char* end = nullptr;
            const double v = std::strtod(text.c_str(), &end);
            if (text.empty() || *end != '\0' || !std::isfinite(v))
              return "expects a finite number, not '" + text + "'";
            return {};
          },
          "NUMBER"};
}

}  // namespace scenekb::perception::bench
