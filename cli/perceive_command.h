// `scenekb perceive FRAME`: one frame (a PCD cloud, or a depth + colour image pair) through the
// perception runner (segmentation, and LINE-MOD&HS or LINE-MOD with a model file), its
// observations fed to a world model: the table, the segments, the recognitions, and the
// objects and relations the rule file makes of them (text or JSON); or, with --observations,
// the observations themselves as JSON lines for `scenekb replay`.
#pragma once

#include <memory>
#include <string>

#include "command.h"

namespace scenekb::cli {

std::unique_ptr<Command> perceive_command();

/// The rule file `perceive` uses without --rules: rules/tabletop.yaml under the working
/// directory, else the copy installed beside this program (share/scenekb/rules, found from
/// the executable's own path, wherever the prefix is). Empty if neither exists.
std::string default_rules_path();

}  // namespace scenekb::cli
