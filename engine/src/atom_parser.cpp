// Ground atoms from text, with the rule language's lexical rules (syntax.h): the same text a
// facts file holds. Flat by construction (an argument is a value, never a nested term), so
// no input can make it recurse.
#include "atom_parser.h"

#include "scenekb/engine/errors.h"
#include "scenekb/engine/syntax.h"

namespace scenekb::engine::internal {

namespace {

class Reader {
 public:
  // With `intern`, symbols are interned; without, only looked up (unknown ones are noted).
  Reader(std::string_view text, const SymbolTable& symbols, SymbolTable* intern)
      : text_(text), symbols_(symbols), intern_(intern) {}
  bool unknown_symbol = false;

  ParsedAtom atom() {
    skip_space();
    ParsedAtom out;
    out.predicate = identifier();
    if (const std::string problem = predicate_name_problem(out.predicate); !problem.empty()) {
      pos_ -= out.predicate.size();
      fail(problem);
    }
    skip_space();
    if (peek() == '(') {
      ++pos_;
      skip_space();
      if (peek() != ')') {
        while (true) {
          out.args.push_back(term());
          skip_space();
          if (peek() == ',') {
            ++pos_;
            skip_space();
            continue;
          }
          if (peek() == ')') break;
          fail(pos_ >= text_.size() ? "missing ')'" : "expected ',' or ')'");
        }
      }
      ++pos_;
    }
    skip_space();
    if (pos_ != text_.size()) fail("unexpected text after the atom");
    return out;
  }

 private:
  [[noreturn]] void fail(const std::string& message) const {
    throw ParseError(message, static_cast<int>(pos_) + 1);
  }

  char peek() const { return pos_ < text_.size() ? text_[pos_] : '\0'; }

  void skip_space() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t' ||
                                   text_[pos_] == '\n' || text_[pos_] == '\r')) {
      ++pos_;
    }
  }

  static bool ident_char(char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' || (c >= '0' && c <= '9');
  }

  std::string identifier() {
    const std::size_t start = pos_;
    while (pos_ < text_.size() && ident_char(text_[pos_])) ++pos_;
    if (pos_ == start || !is_identifier(text_.substr(start, pos_ - start))) {
      pos_ = start;
      fail("expected a predicate name");
    }
    return std::string(text_.substr(start, pos_ - start));
  }

  Term term() {
    const char c = peek();
    if (c == '\'' || c == '"') {
      QuotedText q = scan_quoted(text_.substr(pos_));
      if (!q.error.empty()) {
        pos_ += q.error_at;
        fail(q.error);
      }
      pos_ += q.length;
      return symbol(q.value);
    }
    if (c == '?') fail("variables are not allowed in a ground atom");
    bool negative = false;
    if (c == '-') {
      negative = true;
      ++pos_;
      skip_space();
    }
    const char d = peek();
    const bool starts_number =
        (d >= '0' && d <= '9') ||
        (d == '.' && pos_ + 1 < text_.size() && text_[pos_ + 1] >= '0' && text_[pos_ + 1] <= '9');
    if (starts_number) {
      const std::size_t start = pos_;
      NumberText n = scan_number(text_.substr(pos_));
      if (!n.error.empty()) fail(n.error);
      pos_ += n.length;
      if (n.is_float) return Term::real(negative ? -n.value : n.value);
      auto v = signed_integer(n.magnitude, negative);
      if (!v) {
        pos_ = start;
        fail("integer out of range (integers have 64 bits)");
      }
      return Term::integer(*v);
    }
    if (negative) fail("expected a number after '-'");
    const std::size_t start = pos_;
    while (pos_ < text_.size() && ident_char(text_[pos_])) ++pos_;
    const std::string_view word = text_.substr(start, pos_ - start);
    if (word.empty() || !is_identifier(word)) {
      pos_ = start;
      fail("expected a value: a name, a number or a quoted symbol");
    }
    if (is_keyword(word)) {
      pos_ = start;
      fail("'" + std::string(word) + "' is a keyword: write '" + std::string(word) +
           "' in quotes for the symbol");
    }
    return symbol(word);
  }

  Term symbol(std::string_view name) {
    if (intern_ != nullptr) return Term::symbol(intern_->intern(name));
    const SymbolId id = symbols_.find(name);
    if (!id.valid()) {
      unknown_symbol = true;
      return Term::integer(0);  // a placeholder: the caller learns the atom names nothing
    }
    return Term::symbol(id);
  }

  std::string_view text_;
  const SymbolTable& symbols_;
  SymbolTable* intern_;
  std::size_t pos_ = 0;
};

}  // namespace

ParsedAtom parse_atom(std::string_view text, SymbolTable& symbols) {
  return Reader(text, symbols, &symbols).atom();
}

ParsedAtom parse_known_atom(std::string_view text, const SymbolTable& symbols,
                            bool& unknown_symbol) {
  Reader reader(text, symbols, nullptr);
  ParsedAtom atom = reader.atom();
  unknown_symbol = reader.unknown_symbol;
  return atom;
}

}  // namespace scenekb::engine::internal
