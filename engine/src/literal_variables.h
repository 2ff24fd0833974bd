// Which variables a rule's literals use and bind, and how they are named in messages: what
// compiling a rule, an update or a query asks of its body before planning it. Internal to
// the engine.
#pragma once

#include <set>
#include <string>
#include <vector>

#include "scenekb/engine/rule.h"
#include "scenekb/engine/source_location.h"

namespace scenekb::engine::internal {

/// Appends the variables of `p` not in `out` yet, in order.
void pattern_variables(const Pattern& p, std::vector<std::string>& out);
/// Every variable `l` mentions (an aggregate's body's too), each once, in order.
std::vector<std::string> literal_variables(const Literal& l);
/// Variables bound by a positive condition or an assignment of `body`.
std::set<std::string> binding_variables(const std::vector<Literal>& body);
/// The position of each literal among the positive ones and among the negated ones (-1 for
/// the other kinds), as justifications number their in- and out-lists.
void number_literals(const std::vector<Literal>& body, std::vector<int>& positive,
                     std::vector<int>& negated);

/// Where `l` was written, else `fallback`. By value: a caller may pass a temporary as the
/// fallback.
SourceLocation where(const Literal& l, const SourceLocation& fallback);
/// `?name`, whether or not the name has its '?'.
std::string var_text(const std::string& name);

}  // namespace scenekb::engine::internal
