#include "validators.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "scenekb/rules/diagnostics.h"

namespace scenekb::cli {

namespace {

// A finite number, all of the text (std::stod alone takes "525abc" for 525 and "nan").
std::optional<double> finite_number(const std::string& text) {
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::logic_error&) {
    return std::nullopt;
  }
  if (used != text.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

}  // namespace

const CLI::Validator kFiniteNumber(
    [](std::string& text) -> std::string {
      if (finite_number(text)) return {};
      return "expects a finite number, not '" + rules::brief(text) + "'";
    },
    "NUMBER");

const CLI::Validator kNotEmpty(
    [](std::string& text) -> std::string {
      return text.empty() ? std::string("expects a path, not an empty one") : std::string();
    },
    "PATH");

const CLI::Validator kCount(
    [](std::string& text) -> std::string {
      const bool digits =
          !text.empty() && text.size() <= 19 &&
          std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
      if (digits) return {};
      return "expects a whole number of at most 19 digits, not '" + rules::brief(text) + "'";
    },
    "N");

const CLI::Validator kPositiveCount(
    [](std::string& text) -> std::string {
      const bool digits =
          !text.empty() && text.size() <= 19 &&
          std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
      if (digits && std::stoull(text) > 0) return {};
      return "expects a whole number of at least 1, not '" + rules::brief(text) + "'";
    },
    "N");

}  // namespace scenekb::cli
