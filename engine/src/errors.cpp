#include "scenekb/engine/errors.h"

#include <utility>

namespace scenekb::engine {

std::string SourceLocation::to_string() const {
  std::string s = file;
  if (line > 0) {
    if (!s.empty()) s.push_back(':');
    s.append(std::to_string(line));
    if (column > 0) {
      s.push_back(':');
      s.append(std::to_string(column));
    }
  }
  return s;
}

namespace {
std::string with_location(const std::string& message, const SourceLocation& location) {
  return location.known() ? location.to_string() + ": " + message : message;
}
}  // namespace

EngineError::EngineError(const std::string& message, SourceLocation location)
    : std::runtime_error(with_location(message, location)),
      location_(std::move(location)),
      detail_(message) {}

StratificationError::StratificationError(const std::string& message, std::vector<std::string> cycle,
                                         SourceLocation location)
    : EngineError(message, std::move(location)), cycle_(std::move(cycle)) {}

ResourceLimitError::ResourceLimitError(const std::string& message, std::string limit,
                                       std::size_t value, std::string rule, SourceLocation location)
    : EngineError(message, std::move(location)),
      limit_(std::move(limit)),
      value_(value),
      rule_(std::move(rule)) {}

ParseError::ParseError(const std::string& message, int column)
    : EngineError("column " + std::to_string(column) + ": " + message), column_(column) {}

InternalError::InternalError(const std::string& what_broke, const char* file, int line)
    : std::logic_error("internal error (a bug in scenekb, please report it): " + what_broke +
                       " at " + file + ":" + std::to_string(line)) {}

}  // namespace scenekb::engine
