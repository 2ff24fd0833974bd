// One rule file as read from YAML: its sections, each entry with where it was written.
// Internal to scenekb::rules; the loader merges documents and checks them.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "syntax.h"

namespace scenekb::rules::internal {

/// A parameter's value: a number or a symbol.
struct ParamValue {
  enum class Kind { kInt, kFloat, kSymbol };
  Kind kind = Kind::kFloat;
  std::int64_t int_value = 0;
  double float_value = 0;
  std::string symbol;
};

struct ParamDef {
  std::string name;
  SourceLocation location;
  ParamValue value;
};

enum class ArgType { kAny, kNumber, kSymbol };

/// One argument of a declaration, or one field of a record type: `x: number`, `at: point`, or
/// a type alone (an argument without a name, reached by position only).
struct FieldDecl {
  std::string name;  // empty: unnamed
  std::string type;  // number, symbol, any, or the name of a record type
  SourceLocation location;
  SourceLocation type_location;

  friend bool operator==(const FieldDecl& a, const FieldDecl& b) {
    return a.name == b.name && a.type == b.type;
  }
};

/// An entry of `predicates:` or `events:`.
struct PredicateDecl {
  std::string name;
  SourceLocation location;
  std::vector<FieldDecl> fields;
  int key = -1;  // functional in its first `key` fields; -1: not functional
  bool event = false;
};

/// An entry of `types:`: a record of named fields (`point: [x: number, y: number, z: number]`),
/// or a view (`box: {of: [pose, extents]}`): an object's values of those attributes, joined.
struct TypeDecl {
  std::string name;
  SourceLocation location;
  std::vector<FieldDecl> fields;
  std::vector<Text> of;  // a view's attributes
};

struct RuleDef {
  std::string name;
  SourceLocation location;  // of the name
  std::vector<Text> when;
  std::optional<Text> then;
  bool replace = false;
  bool disable = false;  // `disable: true`: takes the included rule of its name away
};

/// One entry of an update's `else:` list.
struct AlternativeDef {
  SourceLocation location;
  std::vector<Text> when;
  std::vector<Text> actions;
};

struct UpdateDef {
  std::string name;
  SourceLocation location;
  std::optional<Text> on;
  std::vector<Text> when;
  std::vector<Text> actions;
  std::vector<AlternativeDef> otherwise;  // `else:`
  bool replace = false;
  bool disable = false;  // `disable: true`: takes the included update of its name away
};

/// An entry of `conditions:` or `actions:`: a named group of conditions or actions that rules
/// and updates use as one item (`forget_object(?o)`), its parameters substituted.
struct GroupDef {
  std::string name;
  SourceLocation location;
  std::vector<std::string> parameters;  // variable names, without '?'
  std::vector<Text> items;
};

struct Document {
  std::string path;
  int version = 0;
  std::vector<Text> includes;             // as written, relative to the file
  std::vector<PredicateDecl> predicates;  // and events
  std::vector<TypeDecl> types;
  std::vector<ParamDef> params;
  std::vector<RuleDef> rules;
  std::vector<UpdateDef> updates;
  std::vector<Text> exports;  // `export:`, as written
  std::vector<GroupDef> condition_groups;
  std::vector<GroupDef> action_groups;
};

/// `HEAD if CONDITION, CONDITION, ...` into `r`'s `then:` and `when:`: the conditions are
/// separated by the commas outside parentheses and quotes, each keeping its position.
void one_line_rule(const Text& t, RuleDef& r, Diagnostics& diagnostics);

/// The items of a `when:` or `do:` line: `a, b` is two, split at the commas outside
/// parentheses and quotes, each keeping its own position.
std::vector<Text> comma_items(const Text& t, Diagnostics& diagnostics);

/// Parses `text` (the contents of `path`) into a Document, reporting every problem of shape
/// (YAML syntax, unknown or misplaced keys, wrong kinds of values) to `diagnostics`. What can
/// be read is kept, so later checks can report more.
Document read_document(const std::string& path, const std::string& text, Diagnostics& diagnostics);

}  // namespace scenekb::rules::internal
