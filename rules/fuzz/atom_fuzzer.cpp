// libFuzzer target: any text as an atom (Engine::parse_atom) and as every kind of rule-language
// item (a condition, a pattern, an action, an expression: the parsers of rule files, facts
// files, --query and explain). Never a crash or a sanitizer report, and an atom that parses
// formats to text that parses back to the same atom.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "scenekb/engine/engine.h"
#include "syntax.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  scenekb::engine::Engine e;
  try {
    const scenekb::engine::Atom a = e.parse_atom(text);
    const std::string written = e.format(a);
    if (!(e.parse_atom(written) == a)) __builtin_trap();
  } catch (const scenekb::engine::EngineError&) {
    // ParseError, ArityError, EngineError for a bad name: all typed, all fine.
  }
  namespace internal = scenekb::rules::internal;
  const internal::Text item{text, {"fuzz", 1, 1}, true, {}};
  std::vector<internal::SyntaxError> errors;
  if (auto c = internal::parse_condition(item, errors)) (void)internal::to_text(c->node);
  (void)internal::parse_pattern(item, errors);
  (void)internal::parse_action(item, errors);
  if (auto n = internal::parse_expression(item, errors)) (void)internal::to_text(*n);
  return 0;
}
