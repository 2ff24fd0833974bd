// One line of a JSON lines facts file, read strictly (nlohmann/json): exactly one object, with
// "pred" or "event", and "args". Internal to scenekb::rules.
#pragma once

#include <string>
#include <string_view>

#include "scenekb/rules/diagnostics.h"
#include "scenekb/rules/facts_file.h"

namespace scenekb::rules::internal {

/// Reads `text`, line `line` (1-based) of `path`, into `out.facts` or `out.events`. Problems
/// (JSON syntax, anything after the object, unknown keys, a number that is not a finite double
/// or a 64-bit integer, a malformed predicate name) go to `diagnostics` with their column.
void read_json_fact(const std::string& path, int line, std::string_view text, FactsFile& out,
                    Diagnostics& diagnostics);

}  // namespace scenekb::rules::internal
