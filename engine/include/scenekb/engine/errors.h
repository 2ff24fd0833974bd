// Typed exceptions for misuse of the engine's C++ API. Each carries the location of the rule it
// concerns when one is known.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "scenekb/engine/source_location.h"

namespace scenekb::engine {

/// Base of every error the engine throws for bad input through its API.
class EngineError : public std::runtime_error {
 public:
  explicit EngineError(const std::string& message, SourceLocation location = {});
  [[nodiscard]] const SourceLocation& location() const { return location_; }
  /// The message without the location prefix.
  [[nodiscard]] const std::string& detail() const { return detail_; }

 private:
  SourceLocation location_;
  std::string detail_;
};

/// A predicate used with a different number of arguments than it was declared with.
class ArityError : public EngineError {
  using EngineError::EngineError;
};

/// A rule that cannot be evaluated: an unbound variable in its head, a negated pattern or a
/// test; an unknown built-in; a duplicate rule name; an empty body.
class RuleError : public EngineError {
  using EngineError::EngineError;
};

/// The rule set recurses through negation. `cycle()` names the predicates on one such cycle in
/// order, the first repeated at the end (e.g. `p, q, p`).
class StratificationError : public EngineError {
 public:
  StratificationError(const std::string& message, std::vector<std::string> cycle,
                      SourceLocation location = {});
  [[nodiscard]] const std::vector<std::string>& cycle() const { return cycle_; }

 private:
  std::vector<std::string> cycle_;
};

/// An identifier this engine did not issue, or one that no longer names anything: a fact,
/// justification, rule, update rule or predicate id out of range or removed, an atom whose
/// predicate or symbols come from another engine. Every accessor that takes an id throws this
/// rather than reading out of bounds.
class InvalidIdError : public EngineError {
  using EngineError::EngineError;
};

/// An operation would exceed one of the limits in EngineOptions (facts, justifications). The
/// operation is undone: the engine is as it was before the call. `rule()` names the rule that
/// had produced the most justifications when the limit was reached (empty if premises alone
/// exceeded it), the likely runaway.
class ResourceLimitError : public EngineError {
 public:
  ResourceLimitError(const std::string& message, std::string limit, std::size_t value,
                     std::string rule, SourceLocation location);
  /// "max_facts", "max_justifications" or "aggregate group".
  [[nodiscard]] const std::string& limit() const { return limit_; }
  [[nodiscard]] std::size_t value() const { return value_; }
  [[nodiscard]] const std::string& rule() const { return rule_; }

 private:
  std::string limit_;
  std::size_t value_;
  std::string rule_;
};

/// Text that is not a well-formed atom or term; `column()` is 1-based.
class ParseError : public EngineError {
 public:
  ParseError(const std::string& message, int column);
  [[nodiscard]] int column() const { return column_; }

 private:
  int column_;
};

/// A broken invariant of scenekb itself: a bug, never a consequence of bad input, which is
/// reported by the other errors. Not an EngineError, so that no handler of bad input takes it
/// for one: a caller should let it reach the top and report it as a bug. what() says where in
/// the source the invariant broke.
class InternalError : public std::logic_error {
 public:
  InternalError(const std::string& what_broke, const char* file, int line);
};

}  // namespace scenekb::engine

/// Throws engine::InternalError (with the file and line) unless `condition` holds: for what
/// no input can cause.
#define SCENEKB_DEMAND(condition, what_broke)                                                 \
  do {                                                                                        \
    if (!(condition)) throw ::scenekb::engine::InternalError(what_broke, __FILE__, __LINE__); \
  } while (false)
