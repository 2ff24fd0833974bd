// Rendering rule parts as text for explanations and why-not reports.
#pragma once

#include <string>
#include <vector>

#include "compiled_rule.h"
#include "scenekb/engine/explanation.h"

namespace scenekb::engine::internal {

/// `pred(arg, ...)` with bound variables replaced by their values (`bound[slot]` non-zero),
/// unbound ones as `?name`, wildcards as `_`.
std::string render_pattern(const Pattern& pattern, const SlotMap& slots,
                           const std::vector<Term>& values, const std::vector<char>& bound,
                           const SymbolTable& symbols);

/// A body literal as the author wrote it: `on(?x, ?y)`, `not covered(?x)`, `?z < 0.5`.
std::string literal_text(const Literal& literal);

/// An aggregate as the author wrote it: `argmin(?o, ?d | candidate(?x, ?o, ?d))`.
std::string aggregate_text(const Aggregate& aggregate);

/// A test with its top-level operands replaced by their values: `0.3 < 0.05`, `abs(-0.3)`.
std::string evaluated_text(const Expr& test, const std::vector<std::string>& operands);

/// How a variable is shown: `?name`; the engine's own variables for an aggregate's wildcards
/// as `_`.
std::string binding_name(const std::string& variable);

/// `?a=1, ?b=x`: bindings as explain, why-not and update records print them.
std::string bindings_joined(const std::vector<Binding>& bindings);

/// Name/value pairs of the bound slots.
std::vector<Binding> bindings_text(const SlotMap& slots, const std::vector<Term>& values,
                                   const std::vector<char>& bound, const SymbolTable& symbols);

}  // namespace scenekb::engine::internal
