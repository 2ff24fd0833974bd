// Named fields and records: `types:`, arguments by name (`recognition(type=?t)`), record
// variables (`pose(?a, at=?p)`, then `?p.z`), attribute reads in expressions (`pose(?a).at`,
// `box(?a)`) and records passed to built-ins as one value. All of it is flattened here, when
// the file is loaded: the engine sees the positional, scalar rules it always saw.
#include <algorithm>
#include <set>

#include "compiler.h"
#include "scenekb/engine/syntax.h"

namespace scenekb::rules::internal {

namespace {

bool scalar_type(const std::string& t) { return t == "number" || t == "symbol" || t == "any"; }

ArgType scalar_of(const std::string& t) {
  if (t == "number") return ArgType::kNumber;
  if (t == "symbol") return ArgType::kSymbol;
  return ArgType::kAny;
}

const Field* find_field(const RecordType& t, const std::string& name) {
  for (const Field& f : t.fields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

std::string field_list(const std::vector<Field>& fields) {
  std::string s;
  for (const Field& f : fields) s += (s.empty() ? "" : ", ") + (f.name.empty() ? "_" : f.name);
  return s;
}

std::vector<std::string> field_names(const std::vector<Field>& fields) {
  std::vector<std::string> out;
  for (const Field& f : fields) {
    if (!f.name.empty()) out.push_back(f.name);
  }
  return out;
}

// The variables of a record's slots, in order: `p.at.x`, `p.at.y`, ... An unnamed field (of
// an attribute declared without names) is numbered: no rule can spell it, nor needs to.
void leaves(const std::string& prefix, const std::vector<Field>& fields,
            std::vector<std::pair<std::string, ArgType>>& out) {
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const Field& f = fields[i];
    const std::string name = prefix + "." + (f.name.empty() ? std::to_string(i + 1) : f.name);
    if (f.record != nullptr) {
      leaves(name, f.record->fields, out);
    } else {
      out.emplace_back(name, f.scalar);
    }
  }
}

Node variable_node(const std::string& name, const Node& at) {
  Node v;
  v.kind = Node::Kind::kVariable;
  v.name = name;
  v.location = at.location;
  v.length = at.length;
  return v;
}

Node wildcard_node(const Node& at) {
  Node w;
  w.kind = Node::Kind::kWildcard;
  w.location = at.location;
  return w;
}

}  // namespace

void leaf_types(const RecordType& t, std::vector<ArgType>& out) {
  for (const Field& f : t.fields) {
    if (f.record != nullptr) {
      leaf_types(*f.record, out);
    } else {
      out.push_back(f.scalar);
    }
  }
}

// --- Types --------------------------------------------------------------------------------

void Compiler::declare_types() {
  for (const TypeDecl& t : m_.types) {
    if (scalar_type(t.name) || !engine::predicate_name_problem(t.name).empty()) {
      d_.error(t.location,
               scalar_type(t.name) ? "'" + t.name + "' is a type already"
                                   : engine::predicate_name_problem(t.name),
               t.name.size());
      continue;
    }
    type_decls_[t.name] = &t;
  }
  for (const auto& [name, decl] : type_decls_) {
    if (!decl->of.empty()) continue;
    std::vector<std::string> resolving;
    record_type(name, resolving);
  }
}

const RecordType* Compiler::record_type(const std::string& name,
                                        std::vector<std::string>& resolving) {
  if (auto it = types_.find(name); it != types_.end()) return it->second.get();
  auto d = type_decls_.find(name);
  if (d == type_decls_.end() || bad_types_.count(name) > 0) return nullptr;
  if (std::find(resolving.begin(), resolving.end(), name) != resolving.end()) {
    std::string cycle;
    for (auto it = std::find(resolving.begin(), resolving.end(), name); it != resolving.end();
         ++it) {
      cycle += *it + " -> ";
    }
    d_.error(d->second->location, "type '" + name + "' contains itself: " + cycle + name,
             name.size());
    bad_types_.insert(name);
    return nullptr;
  }
  resolving.push_back(name);
  auto t = std::make_unique<RecordType>();
  t->name = name;
  t->location = d->second->location;
  bool ok = true;
  for (const FieldDecl& fd : d->second->fields) {
    Field f;
    if (!resolve_field(fd, f, resolving)) {
      ok = false;
      continue;
    }
    t->slots += f.slots;
    t->fields.push_back(std::move(f));
  }
  resolving.pop_back();
  if (!ok) {
    bad_types_.insert(name);
    return nullptr;
  }
  return (types_[name] = std::move(t)).get();
}

bool Compiler::resolve_field(const FieldDecl& decl, Field& out,
                             std::vector<std::string>& resolving) {
  out.name = decl.name;
  out.location = decl.location;
  if (scalar_type(decl.type)) {
    out.scalar = scalar_of(decl.type);
    out.slots = 1;
    return true;
  }
  auto d = type_decls_.find(decl.type);
  if (d == type_decls_.end()) {
    std::vector<std::string> names = {"number", "symbol", "any"};
    std::string records;
    for (const auto& [name, t] : type_decls_) {
      if (!t->of.empty()) continue;  // a view is no field's type
      names.push_back(name);
      records += ", " + name;
    }
    d_.error(decl.type_location,
             "unknown argument type '" + decl.type + "'" + suggestion(decl.type, names) +
                 ": expected number, symbol or any" +
                 (records.empty() ? "" : ", or a record type (" + records.substr(2) + ")"),
             decl.type.size());
    out.scalar = ArgType::kAny;  // the predicate is still declared: one mistake, one error
    return false;
  }
  if (!d->second->of.empty()) {
    d_.error(decl.type_location,
             "'" + decl.type +
                 "' is a view (what it joins is read from an object), not a type a field can "
                 "hold",
             decl.type.size());
    return false;
  }
  const RecordType* r = record_type(decl.type, resolving);
  if (r == nullptr) return false;  // reported where the type is declared
  out.record = r;
  out.slots = r->slots;
  return true;
}

// A view's fields are those of its attributes after their key, in order.
void Compiler::declare_views() {
  for (const auto& [name, decl] : type_decls_) {
    if (decl->of.empty()) continue;
    if (preds_.count(name) > 0) continue;  // reported with the predicates
    auto t = std::make_unique<RecordType>();
    t->name = name;
    t->location = decl->location;
    bool ok = true;
    for (const Text& attribute : decl->of) {
      auto p = preds_.find(attribute.text);
      if (p == preds_.end() || p->second.key_fields != 1 ||
          p->second.role != PredicateInfo::Role::kPremise) {
        d_.error(attribute.location,
                 p == preds_.end()
                     ? "unknown predicate '" + attribute.text + "'" +
                           suggestion(attribute.text, predicate_names())
                     : "'" + attribute.text +
                           "' is not an attribute of one object: a view joins predicates "
                           "declared with key: 1",
                 attribute.text.size());
        ok = false;
        continue;
      }
      for (std::size_t i = 1; i < p->second.fields.size(); ++i) {
        const Field& f = p->second.fields[i];
        if (f.name.empty() || find_field(*t, f.name) != nullptr) {
          d_.error(
              attribute.location,
              f.name.empty()
                  ? "'" + attribute.text + "' has unnamed arguments: a view's fields are named"
                  : "field '" + f.name + "' of '" + attribute.text + "' is in the view already",
              attribute.text.size());
          ok = false;
          continue;
        }
        t->fields.push_back(f);
        t->slots += f.slots;
      }
      t->of.push_back(attribute.text);
    }
    if (ok) types_[name] = std::move(t);
  }
}

// --- Patterns -----------------------------------------------------------------------------

bool Compiler::expand_pattern(Node& call, const Pred& p, bool create) {
  const bool named = std::any_of(call.args.begin(), call.args.end(),
                                 [](const Node& a) { return !a.label.empty(); });
  const auto given = static_cast<int>(call.args.size());
  if (p.fields.empty() || (!named && given == p.arity)) {
    if (named) {
      const Node& a = *std::find_if(call.args.begin(), call.args.end(),
                                    [](const Node& x) { return !x.label.empty(); });
      d_.error(a.label_location,
               "'" + p.name + "' is derived: its arguments have no names; write them in order",
               a.label.size());
      return false;
    }
    if (given != p.arity) {
      arity_error(call, p);
      return false;
    }
    return true;
  }
  const auto fields = static_cast<int>(p.fields.size());
  if (!named && given != fields) {
    arity_error(call, p);
    return false;
  }
  std::vector<const Node*> by_field(p.fields.size(), nullptr);
  std::size_t positional = 0;
  bool ok = true;
  for (const Node& a : call.args) {
    if (a.label.empty()) {
      if (positional != static_cast<std::size_t>(&a - call.args.data())) {
        d_.error(a.location, "an argument in order after one given by name", a.length);
        ok = false;
        continue;
      }
      if (positional >= p.fields.size()) {
        arity_error(call, p);
        return false;
      }
      by_field[positional++] = &a;
      continue;
    }
    const auto f = std::find_if(p.fields.begin(), p.fields.end(),
                                [&](const Field& x) { return x.name == a.label; });
    if (f == p.fields.end()) {
      d_.error(a.label_location,
               "'" + p.name + "' has no field '" + a.label + "'" +
                   suggestion(a.label, field_names(p.fields)) +
                   " (its fields: " + field_list(p.fields) + ")",
               a.label.size());
      ok = false;
      continue;
    }
    const auto i = static_cast<std::size_t>(f - p.fields.begin());
    if (by_field[i] != nullptr) {
      d_.error(a.label_location, "field '" + a.label + "' is given twice", a.label.size());
      ok = false;
      continue;
    }
    by_field[i] = &a;
  }
  if (!ok) return false;
  std::vector<Node> flat;
  for (std::size_t i = 0; i < p.fields.size(); ++i) {
    const Field& f = p.fields[i];
    if (by_field[i] == nullptr) {
      if (create) {
        d_.error(call.location,
                 "a created fact gives every field: '" + (f.name.empty() ? "_" : f.name) +
                     "' of '" + p.name + "' is missing",
                 call.name.size());
        ok = false;
        continue;
      }
      for (int s = 0; s < f.slots; ++s) flat.push_back(wildcard_node(call));
      continue;
    }
    if (!expand_field(*by_field[i], f, flat)) ok = false;
  }
  if (!ok) return false;
  call.args = std::move(flat);
  return true;
}

bool Compiler::expand_field(const Node& arg, const Field& f, std::vector<Node>& out) {
  if (f.record == nullptr) {
    out.push_back(arg);
    out.back().label.clear();
    return true;
  }
  if (arg.kind == Node::Kind::kWildcard) {
    for (int s = 0; s < f.slots; ++s) out.push_back(wildcard_node(arg));
    return true;
  }
  if (arg.kind == Node::Kind::kVariable) {
    auto [it, fresh] = records_.try_emplace(arg.name, RecordValue{arg.name, f.record});
    if (!fresh && it->second.type != f.record) {
      d_.error(arg.location,
               "?" + arg.name + " is " +
                   (it->second.type ? "a " + it->second.type->name : std::string("a value")) +
                   " elsewhere, and a " + f.record->name + " here",
               arg.length);
      return false;
    }
  }
  if (auto r = record_value(arg); r && r->type == f.record) {
    slot_variables(*r, arg, out);
    return true;
  }
  d_.error(arg.location,
           "'" + (f.name.empty() ? std::string("_") : f.name) + "' is a " + f.record->name + " (" +
               field_list(f.record->fields) +
               "): match it with a ?variable, a record of that type, or _",
           arg.length);
  return false;
}

// --- Record values ------------------------------------------------------------------------

std::optional<RecordValue> Compiler::record_value(const Node& n) {
  switch (n.kind) {
    case Node::Kind::kVariable: {
      auto it = records_.find(n.name);
      if (it == records_.end() || it->second.type == nullptr) return std::nullopt;
      return it->second;
    }
    case Node::Kind::kCall: {
      auto it = records_.find(to_text(n));
      if (it == records_.end() || it->second.type == nullptr) return std::nullopt;
      return it->second;
    }
    case Node::Kind::kField: {
      if (n.args.empty()) return std::nullopt;
      auto base = record_value(n.args[0]);
      if (!base) return std::nullopt;
      const Field* f = find_field(*base->type, n.name);
      if (f == nullptr || f->record == nullptr) return std::nullopt;
      return RecordValue{base->name + "." + f->name, f->record};
    }
    default:
      break;
  }
  return std::nullopt;
}

std::optional<Node> Compiler::field_variable(const Node& n) {
  const Node& base_node = n.args.front();
  auto base = record_value(base_node);
  if (!base && base_node.kind == Node::Kind::kCall && failed_reads_.count(to_text(base_node)) > 0) {
    return std::nullopt;  // reported where it is read
  }
  if (!base) {
    d_.error(n.location,
             "'" + to_text(base_node) +
                 "' has no fields: only a record (a ?variable matched to a record field, or "
                 "an attribute such as pose(?a)) has",
             base_node.length);
    return std::nullopt;
  }
  const Field* f = find_field(*base->type, n.name);
  if (f == nullptr) {
    d_.error(n.location,
             "a " + base->type->name + " has no field '" + n.name + "'" +
                 suggestion(n.name, field_names(base->type->fields)) +
                 " (its fields: " + field_list(base->type->fields) + ")",
             n.length);
    return std::nullopt;
  }
  if (f->record != nullptr) {
    d_.error(n.location,
             "'" + to_text(n) + "' is a " + f->record->name + " (" + field_list(f->record->fields) +
                 "): pass it to a function that takes one, or read one of its fields",
             n.length);
    return std::nullopt;
  }
  return variable_node(base->name + "." + f->name, n);
}

void Compiler::slot_variables(const RecordValue& r, const Node& at, std::vector<Node>& out) {
  std::vector<std::pair<std::string, ArgType>> slots;
  leaves(r.name, r.type->fields, slots);
  for (const auto& [name, type] : slots) out.push_back(variable_node(name, at));
}

// --- Attribute reads ----------------------------------------------------------------------

bool Compiler::is_attribute_read(const Node& n) const {
  if (n.kind != Node::Kind::kCall || n.infix || function(n.name) != nullptr) return false;
  if (n.name == "new") return false;
  if (types_.count(n.name) > 0) return true;
  // Only what has a value: a functional predicate (any other one is a pattern, which stands
  // alone as a condition, and the error for it says so).
  auto p = preds_.find(n.name);
  return p != preds_.end() && p->second.key_fields >= 0 && !p->second.fields.empty() &&
         p->second.role == PredicateInfo::Role::kPremise;
}

void Compiler::attribute_reads(std::vector<Item>& items, std::set<std::string>& added) {
  const std::size_t written = items.size();
  for (std::size_t i = 0; i < written; ++i) {
    Condition& c = items[i].condition;
    switch (c.kind) {
      case Condition::Kind::kTest:
      case Condition::Kind::kLet:
        attribute_reads(c.node, items, added);
        break;
      case Condition::Kind::kAggregate: {
        // Its conditions bind what they use: its reads are its own.
        std::set<std::string> own;
        attribute_reads(items[i].inner, own);
        if (c.has_value) attribute_reads(c.node, items[i].inner, own);
        break;
      }
      case Condition::Kind::kPattern:
      case Condition::Kind::kNegated:
        break;
    }
  }
}

void Compiler::attribute_reads(Node& n, std::vector<Item>& items, std::set<std::string>& added) {
  if (!is_attribute_read(n)) {
    for (Node& a : n.args) attribute_reads(a, items, added);
    return;
  }
  const std::string name = to_text(n);
  if (failed_reads_.count(name) > 0 || !added.insert(name).second) return;  // once per list
  if (auto known = records_.find(name); known != records_.end()) {
    add_read_patterns(n, known->second, items);
    return;
  }
  // A view reads each of its attributes; a predicate, itself.
  std::vector<const Pred*> sources;
  const RecordType* view = nullptr;
  if (auto t = types_.find(n.name); t != types_.end()) {
    view = t->second.get();
    if (view->of.empty()) {
      d_.error(n.location,
               "'" + n.name +
                   "' is a record type, not a value: read a record from an attribute "
                   "(pose(?a).at) or a view",
               n.name.size());
      failed_reads_.insert(name);
      return;
    }
    for (const std::string& a : view->of) sources.push_back(&preds_.at(a));
  } else {
    sources.push_back(&preds_.at(n.name));
  }
  const std::size_t keys =
      view != nullptr ? 1 : static_cast<std::size_t>(std::max(sources.front()->key_fields, 0));
  const Pred& first = *sources.front();
  if (n.args.size() != keys) {
    if (view == nullptr && n.args.size() > keys) {
      d_.error(n.location,
               "'" + n.name +
                   "' is a predicate, not a function: a pattern stands alone as a 'when:' "
                   "item (in an expression, " +
                   n.name + "(" +
                   (keys == 1   ? std::string("?o")
                    : keys == 0 ? ""
                                : "key...") +
                   ") reads its value)",
               n.name.size());
    } else {
      d_.error(n.location,
               "'" + n.name + "' is read by its key: " + std::to_string(keys) + " argument" +
                   (keys == 1 ? "" : "s") + ", not " + std::to_string(n.args.size()),
               n.length);
    }
    failed_reads_.insert(name);
    return;
  }
  // The value: a scalar, the one record after the key, or a record of the fields after it.
  RecordValue value{name, view};
  if (view == nullptr) {
    const std::vector<Field> rest(first.fields.begin() + static_cast<std::ptrdiff_t>(keys),
                                  first.fields.end());
    if (rest.size() == 1 && rest.front().record != nullptr) {
      value.type = rest.front().record;
    } else if (rest.size() > 1) {
      auto t = std::make_unique<RecordType>();
      t->name = n.name + " value";
      t->fields = rest;
      for (const Field& f : rest) t->slots += f.slots;
      value.type = t.get();
      anonymous_.push_back(std::move(t));
    }
  }
  records_[name] = value;
  add_read_patterns(n, value, items);
}

// The patterns that read `n`'s value into the variables of `value`: one per attribute.
void Compiler::add_read_patterns(const Node& n, const RecordValue& value,
                                 std::vector<Item>& items) {
  const std::string& name = value.name;
  const RecordType* view = nullptr;
  std::vector<const Pred*> sources;
  if (auto t = types_.find(n.name); t != types_.end()) {
    view = t->second.get();
    for (const std::string& a : view->of) sources.push_back(&preds_.at(a));
  } else {
    sources.push_back(&preds_.at(n.name));
  }
  const std::size_t keys = n.args.size();
  for (const Pred* p : sources) {
    Node read;
    read.kind = Node::Kind::kCall;
    read.name = p->name;
    read.location = n.location;
    read.length = n.length;
    read.args.assign(n.args.begin(), n.args.end());
    const std::vector<Field> rest(p->fields.begin() + static_cast<std::ptrdiff_t>(keys),
                                  p->fields.end());
    if (value.type == nullptr) {
      read.args.push_back(variable_node(name, n));
    } else if (view == nullptr && rest.size() == 1) {
      slot_variables(value, n, read.args);
    } else {
      std::vector<std::pair<std::string, ArgType>> slots;
      leaves(name, rest, slots);
      for (const auto& [slot, type] : slots) read.args.push_back(variable_node(slot, n));
    }
    Item item;
    item.condition.kind = Condition::Kind::kPattern;
    item.condition.node = std::move(read);
    item.condition.location = n.location;
    item.predicate = p;
    items.push_back(std::move(item));
  }
}

}  // namespace scenekb::rules::internal
