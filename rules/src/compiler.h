// The rule-program compiler: checks a merged program and builds engine rules from it. Split
// over compile.cpp (vocabulary, rules, strata), compile_expressions.cpp (values, patterns,
// expressions and their types) and compile_updates.cpp (updates and their actions). Internal.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "merged.h"

namespace scenekb::rules::internal {

using engine::Constant;
using engine::Expr;
using engine::PatternArg;

enum class Type { kAny, kNumber, kSymbol, kBool };

inline const char* type_name(Type t) {
  switch (t) {
    case Type::kNumber:
      return "a number";
    case Type::kSymbol:
      return "a symbol";
    case Type::kBool:
      return "true/false";
    case Type::kAny:
      break;
  }
  return "a value";
}

inline Type of(ArgType a) {
  switch (a) {
    case ArgType::kNumber:
      return Type::kNumber;
    case ArgType::kSymbol:
      return Type::kSymbol;
    case ArgType::kAny:
      break;
  }
  return Type::kAny;
}

inline bool is_arithmetic(const std::string& f) {
  static const std::set<std::string> kArithmetic = {"+",     "-",   "*",    "/",     "neg",  "abs",
                                                    "min",   "max", "sqrt", "floor", "ceil", "pow",
                                                    "hypot", "sin", "cos",  "atan2"};
  return kArithmetic.count(f) > 0;
}
inline bool is_order(const std::string& f) {
  return f == "<" || f == "<=" || f == ">" || f == ">=";
}
inline bool is_equality(const std::string& f) { return f == "==" || f == "!="; }
inline bool is_logic(const std::string& f) { return f == "and" || f == "or" || f == "not"; }

/// The clock predicate every rule file has (EngineOptions::clock's default).
inline constexpr const char* kClock = "now";

struct RecordType;

/// A field of a record, or an argument of a predicate: a scalar or a record, spread over
/// `slots` consecutive arguments of the facts (records are flattened when a file is loaded:
/// the engine only ever sees scalars, so its indexes see every coordinate).
struct Field {
  std::string name;  // empty: reached by position only
  ArgType scalar = ArgType::kAny;
  const RecordType* record = nullptr;
  int slots = 1;
  SourceLocation location;
};

/// A record type of `types:`, a view (`box: {of: [pose, extents]}`), or the value of an
/// attribute read in an expression (`pose(?a)`: pose's fields after its key).
struct RecordType {
  std::string name;
  std::vector<Field> fields;
  int slots = 0;
  SourceLocation location;
  std::vector<std::string> of;  // a view: the attributes it joins, by the object
};

/// What a record-valued expression names: the variables of its slots are `name.field...`.
struct RecordValue {
  std::string name;
  const RecordType* type = nullptr;
};

/// The types of a record's slots, in order, appended to `out`.
void leaf_types(const RecordType& t, std::vector<ArgType>& out);

struct Pred {
  std::string name;
  int arity = 0;
  PredicateInfo::Role role = PredicateInfo::Role::kPremise;
  int key = -1;                // in arguments, as the engine counts them
  int key_fields = -1;         // in fields, as the file declares it
  std::vector<ArgType> types;  // declared ones, one per argument; empty for derived
  std::vector<Field> fields;   // declared ones; empty for derived
  SourceLocation location;
};

struct VarInfo {
  Type type = Type::kAny;
  bool bound = false;
  SourceLocation first_use;
};

// One rule's or update's variables.
using Scope = std::map<std::string, VarInfo>;

class Compiler {
 public:
  Compiler(const MergedProgram& m, const engine::Builtins& b, Diagnostics& d)
      : m_(m), builtins_(b), d_(d) {}

  void run(std::vector<engine::Rule>& rules, std::vector<engine::UpdateRule>& updates,
           std::vector<Param>& params, std::vector<PredicateInfo>& predicates);

 private:
  // A parameter written anywhere counts as used, even in an item that fails to compile: the
  // warning is about parameters nothing refers to.
  void mark_referenced_params();

  // --- Vocabulary ---------------------------------------------------------------------------

  std::vector<std::string> predicate_names() const;

  void declare_predicates();

  struct Item {
    Condition condition;
    const Pred* predicate = nullptr;  // for patterns
    std::vector<Item> inner;          // an aggregate's conditions
    std::vector<Node> unknown;        // ... and the unknown patterns among them
  };

  // --- Groups (compile_groups.cpp) ----------------------------------------------------------

  std::vector<Condition> expanded_conditions(const std::vector<Text>& when, bool& ok);
  void expand_condition(Condition c, std::vector<Condition>& out, int depth, bool& ok);
  std::vector<ActionSyntax> expanded_actions(const std::vector<Text>& texts, bool& ok,
                                             bool report_errors);
  void expand_action(const Text& t, const void* substitution, std::vector<ActionSyntax>& out,
                     int depth, bool& ok, bool report_errors);
  bool group_use_fits(const GroupDef& g, const Node& use, int depth);

  // --- Records (compile_records.cpp) ---------------------------------------------------------

  // The types of `types:`, checked (each field's type known, no type containing itself).
  void declare_types();
  const RecordType* record_type(const std::string& name, std::vector<std::string>& resolving);
  bool resolve_field(FieldDecl const& decl, Field& out, std::vector<std::string>& resolving);
  void declare_views();

  // Rewrites a pattern's arguments to the predicate's flat ones: named arguments
  // (`type=?t`) and arguments by field (`pose(?a, ?at, ?rotation)`, a record per field)
  // become positional, omitted fields `_`. Reports and returns false if they do not fit.
  bool expand_pattern(Node& call, const Pred& p, bool create);
  bool expand_field(const Node& arg, const Field& f, std::vector<Node>& out);

  // The record an expression names (a record variable, a field that is a record, an
  // attribute read), or nothing if it is a scalar.
  std::optional<RecordValue> record_value(const Node& n);
  // A field chain `?p.at.x` ending in a scalar: the variable of that slot.
  std::optional<Node> field_variable(const Node& n);
  static void slot_variables(const RecordValue& r, const Node& at, std::vector<Node>& out);

  // Attribute reads in expressions (`pose(?a).at.z`, `box(?a)`, `confidence(?o)`): each
  // adds the pattern that reads it to `items`, once per rule.
  void attribute_reads(std::vector<Item>& items, std::set<std::string>& added);
  void attribute_reads(Node& n, std::vector<Item>& items, std::set<std::string>& added);
  void add_read_patterns(const Node& n, const RecordValue& value, std::vector<Item>& items);
  bool is_attribute_read(const Node& n) const;
  std::optional<Expr> attribute_value(const Node& n, Scope& scope, Type& type);
  // A test as written, its parameters replaced by their values.
  std::string written_text(const Node& n);

  // Heads first: a rule may use a predicate that a later rule derives.
  void parse_heads();

  void arity_error(const Node& call, const Pred& p);

  void report(const std::vector<SyntaxError>& errors);

  const engine::Builtins::Entry* function(const std::string& name) const;

  // --- Values -------------------------------------------------------------------------------

  static Constant constant(const ParamValue& v);

  const ParamDef* param(const Node& n);

  static Type param_type(const ParamDef& p);

  // --- Patterns -----------------------------------------------------------------------------

  // Resolves a call node as a pattern of a known predicate; reports and returns null if it is
  // not one.
  const Pred* pattern_predicate(Node& call, bool create = false);

  // Converts one argument of a pattern. `binding`: a positive pattern or trigger, whose
  // variables it binds; otherwise its variables must be bound already.
  std::optional<PatternArg> pattern_arg(const Node& a, Type declared, Scope& scope, bool binding,
                                        bool head);

  bool check_constant(const Node& a, Type actual, Type declared);

  std::optional<engine::Pattern> pattern(const Node& call, const Pred& p, Scope& scope,
                                         bool binding, bool head = false);

  // --- Expressions --------------------------------------------------------------------------

  // Converts and type-checks an expression; every variable in it must be bound in `scope`.
  std::optional<Expr> expression(const Node& n, Scope& scope, Type& type);

  static Expr ev(const std::string& name) { return Expr::variable(name); }

  static Expr located(Expr e, const Node& n);

  void unbound(const Node& var, const char* where);

  std::optional<Expr> call(const Node& n, Scope& scope, Type& type);

  // A test must say true or false: `abs(?z)` alone is a number, almost always a forgotten
  // comparison.
  std::optional<Expr> test(const Node& n, Scope& scope);

  // --- Rules --------------------------------------------------------------------------------

  // Parses and classifies `when:` items. A call alone is a pattern when its name is a
  // predicate, a test when it is a function.
  std::vector<Item> conditions(const std::vector<Text>& when, bool& ok);

  bool classify(Item& item, std::vector<Node>& unknown, bool inside_aggregate);

  // Binds the variables of positive patterns and lets, then converts every item.
  bool body(std::vector<Item>& items, Scope& scope, std::vector<engine::Literal>& out);
  bool body(std::vector<Item>& items, const std::vector<Node>& unknown, Scope& scope,
            std::vector<engine::Literal>& out);

  std::optional<engine::Literal> aggregate(Item& item, Scope& scope);

  std::optional<engine::Pattern> negated(const Node& call, const Pred& p, Scope& scope);

  std::optional<engine::Rule> compile_rule(const RuleDef& r, const std::optional<Node>& head);

  // --- Updates ------------------------------------------------------------------------------

  std::optional<engine::UpdateRule> compile_update(const UpdateDef& u);

  // Attribute changes (`confidence(?o) += 5`, `clamp confidence(?o) between 0 and 100`) on the
  // same attribute and key chain into one value: read once, changed in order, asserted once.
  struct Attribute {
    std::string key_text;  // e.g. "confidence(?o)"
    const Pred* predicate = nullptr;
    std::vector<std::optional<Expr>> keys;
    std::optional<Expr> value;  // the value so far; empty: the current value, not read yet
    std::string current;        // the variable holding the current value, once read
    SourceLocation location;
  };

  // The conditions and actions of the update or of one alternative, into `out`'s.
  bool branch(const std::vector<Text>& when, const std::vector<Text>& actions, Scope& scope,
              engine::UpdateRule& out);

  bool actions(const std::vector<Text>& texts, Scope& scope, engine::UpdateRule& out);

  bool fresh_identifiers(ActionSyntax& a, Scope& scope, engine::UpdateRule& out);

  const Pred* premise_predicate(Node& target, bool create);

  bool fact_action(const ActionSyntax& written, Scope& scope, engine::UpdateRule& out);

  bool attribute_action(const ActionSyntax& a, Scope& scope, std::vector<Attribute>& attributes,
                        engine::UpdateRule& out);

  // --- Strata -------------------------------------------------------------------------------

  struct Edge {
    std::string head;
    std::string body;
    bool negated;  // or aggregated
    SourceLocation location;
    std::size_t length;  // of the condition, for the caret
    std::string via;     // "not", or the aggregate
  };

  // A negated edge inside a strongly connected component of the predicate graph is recursion
  // through negation. Reported once per component, at a negated condition on the cycle.
  void check_negation_cycles();

  static std::vector<std::string> find_path(
      const std::map<std::string, std::vector<const Edge*>>& out, const std::string& from,
      const std::string& to);

  const MergedProgram& m_;
  const engine::Builtins& builtins_;
  Diagnostics& d_;
  std::map<std::string, const ParamDef*> params_;
  std::set<std::string> used_params_;
  std::map<std::string, Pred> preds_;
  std::map<std::string, const TypeDecl*> type_decls_;
  std::set<std::string> bad_types_;
  std::map<std::string, std::unique_ptr<RecordType>> types_;
  std::vector<std::unique_ptr<RecordType>> anonymous_;  // attribute values
  // The record variables of the rule or update being compiled, and its attribute reads.
  std::map<std::string, RecordValue> records_;
  std::set<std::string> failed_reads_;     // reported once; their uses stay quiet
  std::map<std::string, int> group_uses_;  // of the rule or update: numbers each use
  std::vector<std::optional<Node>> heads_;
  std::vector<Edge> edges_;
  std::vector<Node> unknown_patterns_;  // of the conditions being compiled
  const char* context_ = "in a test";   // where expressions being converted are, for messages
  bool in_aggregate_ = false;           // converting an aggregate's conditions
  bool lowered_ = false;                // the expression converted had records spread
};

}  // namespace scenekb::rules::internal
