#include "kb_text.h"

#include <algorithm>

#include "scenekb/engine/syntax.h"

namespace scenekb::cli {

ChangeText change_text(const kb::WorldModel& model, const engine::ChangeSet& changes) {
  ChangeText text;
  for (engine::Change c : changes)
    (c.in ? text.in : text.out).push_back(model.engine().format(c.atom));
  std::sort(text.in.begin(), text.in.end());
  std::sort(text.out.begin(), text.out.end());
  return text;
}

void print_kb(const kb::WorldModel& model, std::ostream& os) {
  // Names as the rule language writes them: quoted where they must be, control characters
  // escaped.
  const auto word = [](const std::string& w) { return w.empty() ? "?" : engine::quote_symbol(w); };
  for (const kb::ObjectState& s : model.objects()) {
    os << "  " << word(s.id) << " " << word(s.type) << " " << word(s.color) << " " << word(s.size)
       << " confidence " << engine::format_term(engine::Term::real(s.confidence), {})
       << (s.in_scene ? " in scene" : " remembered") << (s.in_view ? ", in view" : "") << "\n";
  }
  std::string relations;
  for (const kb::Relation& r : model.relations())
    relations += (relations.empty() ? "" : " ") + r.to_string();
  os << "  relations: " << (relations.empty() ? "none" : relations) << "\n";
}

}  // namespace scenekb::cli
