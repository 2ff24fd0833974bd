// The rule files of one load merged into one program: includes resolved, parameters
// overridden, replaced rules dropped. Internal to scenekb::rules.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "document.h"
#include "scenekb/rules/rule_set.h"

namespace scenekb::rules::internal {

struct MergedProgram {
  std::vector<std::string> files;  // in load order, includes first
  std::vector<PredicateDecl> predicates;
  std::vector<TypeDecl> types;
  std::vector<ParamDef> params;  // the definition in effect for each name
  std::vector<RuleDef> rules;
  std::vector<UpdateDef> updates;
  std::vector<GroupDef> condition_groups;
  std::vector<GroupDef> action_groups;
};

/// Checks `program` and compiles it into `out` (rules, updates, params, predicates, strata),
/// reporting every problem to `diagnostics`. `out` is meaningful only if no error was added.
void compile_program(const MergedProgram& program, const engine::Builtins& builtins,
                     Diagnostics& diagnostics, std::vector<engine::Rule>& rules,
                     std::vector<engine::UpdateRule>& updates, std::vector<Param>& params,
                     std::vector<PredicateInfo>& predicates);

}  // namespace scenekb::rules::internal
