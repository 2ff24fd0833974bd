#include "yaml_text.h"

#include "scenekb/engine/syntax.h"

namespace scenekb::rules::internal {

bool check_yaml_text(const std::string& path, std::string_view text, Diagnostics& diagnostics) {
  const std::optional<engine::TextFault> fault = engine::yaml_text_fault(text);
  if (!fault) return true;
  diagnostics.error({path, fault->line, fault->column}, fault->message);
  return false;
}

}  // namespace scenekb::rules::internal
