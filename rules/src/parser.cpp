// Recursive-descent parsing of the rule language's items: patterns, tests, lets and actions.
//
//   condition := 'not' call | 'let' VAR '=' aggregate | 'let' VAR '=' expr | expr
//   aggregate := 'count' '(' conditions ')' | ('sum'|'min'|'max') '(' expr '|' conditions ')'
//              | ('argmin'|'argmax') '(' VAR ',' expr '|' conditions ')'
//   conditions := condition (',' condition)*     (min and max without '|' are functions)
//   action    := ('create' | 'forget') call | call ('=' | '+=' | '-=') expr
//              | 'clamp' call 'between' sum 'and' sum
//   expr      := and ('or' and)*          and := not ('and' not)*
//   not       := 'not' not | compare      compare := sum (('<'|'<='|'>'|'>='|'=='|'!=') sum)?
//   sum       := product (('+'|'-') product)*
//   product   := unary (('*'|'/') unary)* unary := '-' unary | primary
//   primary   := (NUMBER | STRING | VAR | PARAM | '_' | IDENT | IDENT '(' [arg (',' arg)*] ')'
//              | '(' expr ')') ('.' IDENT)*
//   arg       := [IDENT '='] expr             (an argument given by its field's name)
#include <algorithm>
#include <deque>
#include <stdexcept>

#include "scenekb/engine/engine.h"
#include "scenekb/engine/syntax.h"
#include "syntax.h"

namespace scenekb::rules::internal {

namespace {

// How deep parentheses, calls and prefix operators may nest, and how deep the tree of an
// item may be (a flat sum of n terms is n deep). Every later stage recurses over the tree.
constexpr int kMaxNesting = 100;
constexpr std::size_t kMaxTreeDepth = engine::Engine::kMaxExpressionDepth;

struct Token {
  enum class Kind { kEnd, kIdent, kVariable, kParam, kInt, kFloat, kString, kPunct };
  Kind kind = Kind::kEnd;
  std::string text;  // identifier/variable/parameter name, string contents, or punctuation
  std::size_t offset = 0;
  std::size_t length = 0;
  std::uint64_t magnitude = 0;  // kInt: the digits, so that -9223372036854775808 reads
  double float_value = 0;
};

bool ident_start(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool ident_char(char c) { return ident_start(c) || (c >= '0' && c <= '9'); }
bool digit(char c) { return c >= '0' && c <= '9'; }

// Thrown inside the parser only; turned into a SyntaxError at the entry points.
struct Failure {
  std::size_t offset;
  std::size_t length;
  std::string message;
};

class Lexer {
 public:
  explicit Lexer(const std::string& s) : s_(s) {}

  /// The next token, or kEnd at the end (again and again). Lexing on demand: a parse error
  /// early in a 10 MB item stops the work there.
  Token token() {
    while (i_ < s_.size() &&
           (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r')) {
      ++i_;
    }
    if (i_ < s_.size()) return next();
    Token end;
    end.offset = s_.size();
    return end;
  }

 private:
  Token next() {
    Token t;
    t.offset = i_;
    const char c = s_[i_];
    if (c == '?' || c == '$') {
      ++i_;
      const std::size_t begin = i_;
      while (i_ < s_.size() && ident_char(s_[i_])) ++i_;
      if (i_ == begin) {
        throw Failure{t.offset, 1,
                      std::string(c == '?' ? "a variable" : "a parameter") +
                          " needs a name after '" + c + "', e.g. " +
                          (c == '?' ? "?block" : "$tolerance")};
      }
      t.kind = c == '?' ? Token::Kind::kVariable : Token::Kind::kParam;
      t.text = s_.substr(begin, i_ - begin);
      if (c == '?' && t.text.starts_with("__")) {
        // The compiler names its own variables so (an attribute's old value, say).
        throw Failure{t.offset, i_ - t.offset,
                      "variables starting with '__' are reserved for the rule compiler"};
      }
    } else if (ident_start(c)) {
      while (i_ < s_.size() && ident_char(s_[i_])) ++i_;
      t.kind = Token::Kind::kIdent;
      t.text = s_.substr(t.offset, i_ - t.offset);
    } else if (digit(c) || (c == '.' && i_ + 1 < s_.size() && digit(s_[i_ + 1]))) {
      number(t);
    } else if (c == '\'' || c == '"') {
      engine::QuotedText q = engine::scan_quoted(std::string_view{s_}.substr(i_));
      if (!q.error.empty()) throw Failure{i_ + q.error_at, 1, q.error};
      t.kind = Token::Kind::kString;
      t.text = std::move(q.value);
      i_ += q.length;
    } else {
      static const char* const kTwo[] = {"<=", ">=", "==", "!=", "+=", "-="};
      t.kind = Token::Kind::kPunct;
      for (const char* two : kTwo) {
        if (s_.compare(i_, 2, two) == 0) {
          t.text = two;
          i_ += 2;
          t.length = 2;
          return t;
        }
      }
      if (c == '.' && i_ + 1 < s_.size() && ident_start(s_[i_ + 1])) {
        // `?p.x`: a field. (A '.' before a digit starts a number, above.)
        t.kind = Token::Kind::kPunct;
        t.text = ".";
        ++i_;
        t.length = 1;
        return t;
      }
      if (std::string("()<>+-*/,=|").find(c) == std::string::npos) {
        throw Failure{t.offset, 1, std::string("unexpected character '") + c + "'"};
      }
      t.text = std::string(1, c);
      ++i_;
    }
    t.length = i_ - t.offset;
    return t;
  }

  // The shared number syntax (engine/syntax.h), so that facts read back as written.
  void number(Token& t) {
    const std::size_t begin = i_;
    const engine::NumberText n = engine::scan_number(std::string_view{s_}.substr(i_));
    i_ += n.length;
    if (!n.error.empty()) throw Failure{begin, n.length, n.error};
    if (n.is_float) {
      t.kind = Token::Kind::kFloat;
      t.float_value = n.value;
    } else {
      t.kind = Token::Kind::kInt;
      t.magnitude = n.magnitude;
    }
  }

  const std::string& s_;
  std::size_t i_ = 0;
};

class Parser {
 public:
  explicit Parser(const Text& text) : text_(text), lexer_(text.text) {}

  Condition condition() {
    Condition c = condition_part();
    finish();
    return c;
  }

  Node pattern() {
    // A name alone is a pattern without arguments (`on: tick`, `then: alarm`).
    const Token& t = peek();
    if (t.kind == Token::Kind::kIdent && !is_keyword(t.text) && t.text != "_" &&
        peek(1).kind == Token::Kind::kEnd) {
      next();
      Node n = make(Node::Kind::kCall, t);
      n.name = t.text;
      return n;
    }
    Node n = call("expected a pattern such as on(?a, ?b)");
    finish();
    return n;
  }

  Node expression() {
    Node n = expr();
    finish();
    return n;
  }

  ActionSyntax action() {
    ActionSyntax a;
    a.location = text_.at(peek().offset);
    if (is_word("create") || is_word("forget")) {
      a.kind = peek().text == "create" ? ActionSyntax::Kind::kCreate : ActionSyntax::Kind::kForget;
      next();
      a.target = call("expected the fact to " + std::string(a.kind == ActionSyntax::Kind::kCreate
                                                                ? "create, e.g. create seen(?o)"
                                                                : "forget, e.g. forget seen(?o)"));
    } else if (is_word("clamp")) {
      a.kind = ActionSyntax::Kind::kClamp;
      next();
      a.target =
          call("expected the attribute to clamp, e.g. clamp confidence(?o) between 0 and 100");
      if (!is_word("between")) fail(peek(), "expected 'between' after the attribute");
      next();
      a.low = sum();
      if (!is_word("and")) fail(peek(), "expected 'and' between the two bounds");
      next();
      a.high = sum();
    } else {
      a.target = call(
          "expected an action: create ..., forget ..., clamp ..., or an attribute change such "
          "as confidence(?o) += 10");
      const Token& op = peek();
      if (op.text == "+=") {
        a.kind = ActionSyntax::Kind::kAdd;
      } else if (op.text == "-=") {
        a.kind = ActionSyntax::Kind::kSubtract;
      } else if (op.text == "=") {
        a.kind = ActionSyntax::Kind::kSet;
      } else {
        fail(op,
             "expected '=', '+=' or '-=' after the attribute (or write create/forget before it)");
      }
      next();
      a.value = expr();
    }
    finish();
    return a;
  }

 private:
  // One condition, ending at the end of the item or (inside an aggregate) before the ',' or
  // ')' that follows it.
  Condition condition_part() {
    Condition c;
    c.location = text_.at(peek().offset);
    if (is_word("let")) {
      const std::size_t let_offset = next().offset;
      const Token& v = peek();
      if (v.kind != Token::Kind::kVariable)
        fail(v, "expected a variable after 'let', e.g. let ?h = 0.05");
      next();
      c.kind = Condition::Kind::kLet;
      c.variable = v.text;
      c.variable_location = text_.at(v.offset);
      expect("=", "expected '=' after the variable of 'let'");
      if (aggregate_ahead()) {
        aggregate(c, let_offset);
      } else {
        c.node = expr();
      }
    } else if (is_word("not") && peek(1).kind == Token::Kind::kIdent && !is_keyword(peek(1).text) &&
               peek(1).text != "_" &&
               (peek(2).kind == Token::Kind::kEnd ||
                (peek(2).kind == Token::Kind::kPunct &&
                 (peek(2).text == "," || peek(2).text == ")")))) {
      // `not alarm`: a predicate without arguments is absent.
      next();
      const Token& name = next();
      c.kind = Condition::Kind::kNegated;
      c.node = make(Node::Kind::kCall, name);
      c.node.name = name.text;
      return c;
    } else if (is_word("not") && peek(1).kind == Token::Kind::kIdent && peek(2).text == "(" &&
               !is_keyword(peek(1).text)) {
      // `not name(...)` may be a negated pattern or logical not of a call; the checker
      // decides by the name. A negated test with more after it is logical not.
      const std::size_t mark = pos_;
      next();
      Node call = primary();
      if (at_end() || is_punct(",") || is_punct(")")) {
        c.kind = Condition::Kind::kNegated;
        c.node = std::move(call);
        return c;
      }
      pos_ = mark;
      c.node = expr();
    } else {
      c.node = expr();
    }
    return c;
  }

  // After `let ?v =`: is this an aggregate? count, sum, argmin and argmax always are (they
  // are not functions); min and max are when a '|' follows at the top level of their
  // parentheses (else they are the functions of two numbers).
  bool aggregate_ahead() const {
    if (peek().kind != Token::Kind::kIdent || peek(1).text != "(") return false;
    const std::string& name = peek().text;
    if (name == "count" || name == "sum" || name == "argmin" || name == "argmax") return true;
    if (name != "min" && name != "max") return false;
    int depth = 0;
    for (std::size_t i = 1;; ++i) {
      const Token& t = peek(i);
      if (t.kind == Token::Kind::kEnd) return false;
      if (t.kind != Token::Kind::kPunct) continue;
      if (t.text == "(") ++depth;
      if (t.text == ")" && --depth == 0) return false;
      if (t.text == "|" && depth == 1) return true;
    }
  }

  // `begin`: where the condition starts (its `let`), for the caret.
  void aggregate(Condition& c, std::size_t begin) {
    const Token& name = next();
    const Nest nest(*this, name);
    c.kind = Condition::Kind::kAggregate;
    c.op = name.text;
    next();  // '('
    if (c.op == "argmin" || c.op == "argmax") {
      const Token& w = peek();
      if (w.kind != Token::Kind::kVariable) {
        fail(w, "expected the variable that " + c.op + " chooses, e.g. " + c.op +
                    "(?o, ?distance | candidate(?o, ?distance))");
      }
      c.witness = make(Node::Kind::kVariable, w);
      c.witness.name = w.text;
      next();
      expect(",", "expected ',' after the variable that " + c.op + " chooses");
    }
    if (c.op != "count") {
      c.has_value = true;
      c.node = expr();
      expect("|", "expected '|' after the value of " + c.op + ", then its conditions, e.g. " +
                      c.op + "(?d | distance(?o, ?d))");
    }
    while (true) {
      c.conditions.push_back(condition_part());
      if (is_punct(")")) break;
      expect(",", "expected ',' between the conditions of " + c.op + ", or ')' after them");
    }
    const Token& close = next();
    c.length = close.offset + close.length - begin;
  }

  // Token `i`, lexed if need be. A deque, so references to tokens stay valid as it grows.
  const Token& at(std::size_t i) const {
    while (tokens_.size() <= i && (tokens_.empty() || tokens_.back().kind != Token::Kind::kEnd)) {
      tokens_.push_back(lexer_.token());
    }
    return tokens_[std::min(i, tokens_.size() - 1)];
  }
  const Token& peek(std::size_t ahead = 0) const { return at(pos_ + ahead); }
  const Token& next() {
    const Token& t = at(pos_);
    if (t.kind != Token::Kind::kEnd) ++pos_;
    return t;
  }
  bool at_end() const { return peek().kind == Token::Kind::kEnd; }
  bool is_word(const char* w) const {
    return peek().kind == Token::Kind::kIdent && peek().text == w;
  }
  static bool is_keyword(const std::string& w) {
    return w == "and" || w == "or" || w == "not" || w == "let";
  }
  bool is_punct(const char* p) const {
    return peek().kind == Token::Kind::kPunct && peek().text == p;
  }

  [[noreturn]] void fail(const Token& t, const std::string& message) const {
    throw Failure{t.offset, std::max<std::size_t>(t.length, 1), message};
  }
  void expect(const char* punct, const std::string& message) {
    if (!is_punct(punct)) fail(peek(), message);
    next();
  }
  void finish() {
    if (!at_end()) {
      const Token& t = peek();
      fail(t, "unexpected '" + brief(text_.text.substr(t.offset, t.length)) +
                  "' after the end of the item");
    }
  }

  // Counts one level of nesting for as long as it lives.
  class Nest {
   public:
    Nest(Parser& p, const Token& at) : p_(p) {
      if (++p_.nesting_ > kMaxNesting) {
        p_.fail(at, "nested too deeply (more than " + std::to_string(kMaxNesting) +
                        " levels of parentheses, calls or prefix operators)");
      }
    }
    ~Nest() { --p_.nesting_; }
    Nest(const Nest&) = delete;
    Nest& operator=(const Nest&) = delete;

   private:
    Parser& p_;
  };

  // Every node records its depth; no item may be deeper than what the compilers recurse over.
  void deepen(Node& n, const Token& at) const {
    std::size_t depth = 0;
    for (const Node& a : n.args) depth = std::max(depth, a.depth);
    n.depth = depth + 1;
    if (n.depth > kMaxTreeDepth) {
      fail(at, "expression nested too deeply (more than " + std::to_string(kMaxTreeDepth) +
                   " levels; a sum of that many terms counts as that deep)");
    }
  }

  // An integer literal, negated if `negative`; only -9223372036854775808 needs the sign.
  std::int64_t integer(const Token& t, bool negative) const {
    auto v = engine::signed_integer(t.magnitude, negative);
    if (!v) fail(t, "integer out of range (integers have 64 bits)");
    return *v;
  }

  Node make(Node::Kind kind, const Token& t) const {
    Node n;
    n.kind = kind;
    n.location = text_.at(t.offset);
    n.length = t.length;
    return n;
  }
  // Spans from the first token of `a` to the end of the last token consumed.
  void span(Node& n, std::size_t begin_offset) const {
    const Token& last = tokens_[pos_ == 0 ? 0 : pos_ - 1];
    n.length = last.offset + last.length - begin_offset;
  }
  Node binary(const std::string& op, Node a, Node b, std::size_t begin) const {
    Node n;
    n.kind = Node::Kind::kCall;
    n.name = op;
    n.infix = true;
    n.location = a.location;
    n.args.push_back(std::move(a));
    n.args.push_back(std::move(b));
    span(n, begin);
    deepen(n, tokens_[pos_ == 0 ? 0 : pos_ - 1]);
    return n;
  }

  // One argument of a call: `type=?t` names its field, else it is positional.
  Node argument() {
    const Token& t = peek();
    if (t.kind == Token::Kind::kIdent && !is_keyword(t.text) && t.text != "_" &&
        peek(1).kind == Token::Kind::kPunct && peek(1).text == "=") {
      next();
      next();
      Node n = expr();
      n.label = t.text;
      n.label_location = text_.at(t.offset);
      return n;
    }
    return expr();
  }

  Node call(const std::string& message) {
    const Token& t = peek();
    if (t.kind != Token::Kind::kIdent || is_keyword(t.text) || peek(1).text != "(")
      fail(t, message);
    return primary();
  }

  Node expr() {
    const std::size_t begin = peek().offset;
    Node n = conjunction();
    while (is_word("or")) {
      next();
      n = binary("or", std::move(n), conjunction(), begin);
    }
    return n;
  }
  Node conjunction() {
    const std::size_t begin = peek().offset;
    Node n = negation();
    while (is_word("and")) {
      next();
      n = binary("and", std::move(n), negation(), begin);
    }
    return n;
  }
  Node negation() {
    if (is_word("not")) {
      const Token& t = next();
      Nest nest(*this, t);
      Node n = make(Node::Kind::kCall, t);
      n.name = "not";
      n.args.push_back(negation());
      span(n, t.offset);
      deepen(n, t);
      return n;
    }
    return comparison();
  }
  Node comparison() {
    const std::size_t begin = peek().offset;
    Node n = sum();
    static const char* const kOps[] = {"<", "<=", ">", ">=", "==", "!="};
    for (const char* op : kOps) {
      if (is_punct(op)) {
        next();
        n = binary(op, std::move(n), sum(), begin);
        break;
      }
    }
    if (is_punct("=")) fail(peek(), "'=' is not a comparison: write '==' to compare");
    return n;
  }
  Node sum() {
    const std::size_t begin = peek().offset;
    Node n = product();
    while (is_punct("+") || is_punct("-")) {
      const std::string op = next().text;
      n = binary(op, std::move(n), product(), begin);
    }
    return n;
  }
  Node product() {
    const std::size_t begin = peek().offset;
    Node n = unary();
    while (is_punct("*") || is_punct("/")) {
      const std::string op = next().text;
      n = binary(op, std::move(n), unary(), begin);
    }
    return n;
  }
  Node unary() {
    if (is_punct("-")) {
      const Token& t = next();
      Nest nest(*this, t);
      // A number right after the minus is a negative literal (the only way to write
      // -9223372036854775808, whose magnitude is no int64).
      if (peek().kind == Token::Kind::kInt || peek().kind == Token::Kind::kFloat) {
        const Token& number = next();
        Node operand =
            make(number.kind == Token::Kind::kInt ? Node::Kind::kInt : Node::Kind::kFloat, number);
        if (number.kind == Token::Kind::kInt) {
          operand.int_value = integer(number, true);
          operand.float_value = static_cast<double>(operand.int_value);
        } else {
          operand.float_value = -number.float_value;
        }
        operand.location = text_.at(t.offset);
        span(operand, t.offset);
        return operand;
      }
      Node operand = unary();
      Node n = make(Node::Kind::kCall, t);
      n.name = "neg";
      n.args.push_back(std::move(operand));
      span(n, t.offset);
      deepen(n, t);
      return n;
    }
    return primary();
  }
  // An atom and the fields read from it: `?p.at.x`.
  Node primary() {
    const std::size_t begin = peek().offset;
    Node n = atom();
    while (is_punct(".")) {
      const Token& dot = next();
      const Token& name = peek();
      if (name.kind != Token::Kind::kIdent || is_keyword(name.text) || name.text == "_") {
        fail(name, "expected a field's name after '.', e.g. ?p.x");
      }
      next();
      Node field = make(Node::Kind::kField, name);
      field.name = name.text;
      field.location = n.location;
      field.args.push_back(std::move(n));
      span(field, begin);
      deepen(field, dot);
      n = std::move(field);
    }
    return n;
  }

  Node atom() {
    const Token& t = peek();
    switch (t.kind) {
      case Token::Kind::kInt: {
        next();
        Node n = make(Node::Kind::kInt, t);
        n.int_value = integer(t, false);
        n.float_value = static_cast<double>(n.int_value);
        return n;
      }
      case Token::Kind::kFloat: {
        next();
        Node n = make(Node::Kind::kFloat, t);
        n.float_value = t.float_value;
        return n;
      }
      case Token::Kind::kString: {
        next();
        Node n = make(Node::Kind::kString, t);
        n.name = t.text;
        return n;
      }
      case Token::Kind::kVariable:
      case Token::Kind::kParam: {
        next();
        Node n =
            make(t.kind == Token::Kind::kVariable ? Node::Kind::kVariable : Node::Kind::kParam, t);
        n.name = t.text;
        return n;
      }
      case Token::Kind::kIdent: {
        if (is_keyword(t.text)) fail(t, "expected a value before '" + t.text + "'");
        next();
        if (t.text == "_") return make(Node::Kind::kWildcard, t);
        if (t.text == "new" && peek().kind == Token::Kind::kVariable) {
          // `new ?o`: a fresh identifier (actions only; the compiler checks where it is).
          Node n = make(Node::Kind::kCall, t);
          n.name = "new";
          const Token& v = next();
          Node var = make(Node::Kind::kVariable, v);
          var.name = v.text;
          n.args.push_back(std::move(var));
          span(n, t.offset);
          return n;
        }
        if (!is_punct("(")) {
          Node n = make(Node::Kind::kSymbol, t);
          n.name = t.text;
          return n;
        }
        Node n = make(Node::Kind::kCall, t);
        n.name = t.text;
        Nest nest(*this, t);
        next();  // (
        if (!is_punct(")")) {
          while (true) {
            if (n.args.size() == static_cast<std::size_t>(engine::Engine::kMaxArity)) {
              fail(peek(), "more than " + std::to_string(engine::Engine::kMaxArity) +
                               " arguments: no predicate or function takes that many");
            }
            n.args.push_back(argument());
            if (is_punct(",")) {
              next();
              continue;
            }
            break;
          }
        }
        if (!is_punct(")")) {
          fail(peek(), at_end() ? "missing ')' to close '" + t.text + "('"
                                : "expected ',' or ')' in the arguments of '" + t.text + "'");
        }
        next();
        span(n, t.offset);
        deepen(n, t);
        return n;
      }
      case Token::Kind::kPunct:
        if (t.text == "(") {
          Nest nest(*this, t);
          next();
          Node n = expr();
          if (!is_punct(")")) fail(peek(), "missing ')'");
          next();
          return n;
        }
        fail(t, "expected a value, found '" + t.text + "'");
      case Token::Kind::kEnd:
        break;
    }
    fail(t, text_.text.find_first_not_of(" \t\r\n") == std::string::npos
                ? "empty item"
                : "the item ends where a value is expected");
  }

  const Text& text_;
  mutable Lexer lexer_;
  mutable std::deque<Token> tokens_;
  std::size_t pos_ = 0;
  int nesting_ = 0;
};

template <class F>
auto guarded(const Text& text, std::vector<SyntaxError>& errors, F f)
    -> std::optional<decltype(f(std::declval<Parser&>()))> {
  try {
    Parser p(text);
    return f(p);
  } catch (const Failure& e) {
    errors.push_back({text.at(e.offset), e.message, e.length});
    return std::nullopt;
  }
}

}  // namespace

std::optional<Condition> parse_condition(const Text& text, std::vector<SyntaxError>& errors) {
  return guarded(text, errors, [](Parser& p) { return p.condition(); });
}

std::optional<Node> parse_pattern(const Text& text, std::vector<SyntaxError>& errors) {
  return guarded(text, errors, [](Parser& p) { return p.pattern(); });
}

std::optional<ActionSyntax> parse_action(const Text& text, std::vector<SyntaxError>& errors) {
  return guarded(text, errors, [](Parser& p) { return p.action(); });
}

std::optional<Node> parse_expression(const Text& text, std::vector<SyntaxError>& errors) {
  return guarded(text, errors, [](Parser& p) { return p.expression(); });
}

}  // namespace scenekb::rules::internal
