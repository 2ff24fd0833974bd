// The rule-program compiler: checks a merged program and builds engine rules from it. Split
// over compile.cpp (vocabulary, rules, strata), compile_expressions.cpp (values, patterns,
// expressions and their types) and compile_updates.cpp (updates and their actions). Internal.
#pragma once

#include <map>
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

struct Pred {
  std::string name;
  int arity = 0;
  PredicateInfo::Role role = PredicateInfo::Role::kPremise;
  int key = -1;
  std::vector<ArgType> types;  // declared ones; empty for derived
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

  // Heads first: a rule may use a predicate that a later rule derives.
  void parse_heads();

  void arity_error(const Node& call, const Pred& p);

  void report(const std::vector<SyntaxError>& errors);

  // --- Values -------------------------------------------------------------------------------

  static Constant constant(const ParamValue& v);

  const ParamDef* param(const Node& n);

  static Type param_type(const ParamDef& p);

  // --- Patterns -----------------------------------------------------------------------------

  // Resolves a call node as a pattern of a known predicate; reports and returns null if it is
  // not one.
  const Pred* pattern_predicate(const Node& call);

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

  struct Item {
    Condition condition;
    const Pred* predicate = nullptr;  // for patterns
    std::vector<Item> inner;          // an aggregate's conditions
    std::vector<Node> unknown;        // ... and the unknown patterns among them
  };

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

  const Pred* premise_predicate(const Node& target, const char* verb);

  bool fact_action(const ActionSyntax& a, Scope& scope, engine::UpdateRule& out);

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
  std::vector<std::optional<Node>> heads_;
  std::vector<Edge> edges_;
  std::vector<Node> unknown_patterns_;  // of the conditions being compiled
  const char* context_ = "in a test";   // where expressions being converted are, for messages
  bool in_aggregate_ = false;           // converting an aggregate's conditions
};

}  // namespace scenekb::rules::internal
