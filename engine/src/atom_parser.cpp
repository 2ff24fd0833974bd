#include "atom_parser.h"

#include <cctype>
#include <charconv>

#include "scenekb/engine/errors.h"

namespace scenekb::engine::internal {

namespace {

class Reader {
 public:
  Reader(std::string_view text, SymbolTable& symbols) : text_(text), symbols_(symbols) {}

  ParsedAtom atom() {
    skip_space();
    ParsedAtom out;
    out.predicate = identifier("a predicate name");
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
          fail("expected ',' or ')'");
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
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }

  static bool ident_start(char c) {
    return std::isalpha(static_cast<unsigned char>(c)) || c == '_';
  }
  static bool ident_char(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  }

  std::string identifier(const char* what) {
    if (!ident_start(peek())) fail(std::string("expected ") + what);
    std::size_t start = pos_;
    while (pos_ < text_.size() && ident_char(text_[pos_])) ++pos_;
    return std::string(text_.substr(start, pos_ - start));
  }

  Term term() {
    char c = peek();
    if (c == '\'' || c == '"') return Term::symbol(symbols_.intern(quoted(c)));
    if (c == '?') fail("variables are not allowed in a ground atom");
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '+' || c == '.') {
      return number();
    }
    if (ident_start(c)) {
      std::string name = identifier("a term");
      if (name == "inf" || name == "nan") fail("'" + name + "' is not a finite number");
      return Term::symbol(symbols_.intern(name));
    }
    fail("expected a term");
  }

  std::string quoted(char quote) {
    ++pos_;
    std::string s;
    while (true) {
      if (pos_ >= text_.size()) fail("unterminated quoted symbol");
      char c = text_[pos_++];
      if (c == quote) return s;
      if (c == '\\') {
        if (pos_ >= text_.size()) fail("unterminated quoted symbol");
        c = text_[pos_++];
      }
      s += c;
    }
  }

  Term number() {
    std::size_t start = pos_;
    if (peek() == '+' || peek() == '-') ++pos_;
    bool is_float = false;
    while (pos_ < text_.size()) {
      char c = text_[pos_];
      if (std::isdigit(static_cast<unsigned char>(c))) {
        ++pos_;
      } else if (c == '.' || c == 'e' || c == 'E') {
        is_float = true;
        ++pos_;
        if ((c == 'e' || c == 'E') && (peek() == '+' || peek() == '-')) ++pos_;
      } else {
        break;
      }
    }
    std::string_view digits = text_.substr(start, pos_ - start);
    if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
    const char* first = digits.data();
    const char* last = digits.data() + digits.size();
    if (is_float) {
      double v = 0;
      auto [end, ec] = std::from_chars(first, last, v);
      if (ec != std::errc() || end != last) {
        pos_ = start;
        fail("malformed number");
      }
      return Term::real(v);
    }
    std::int64_t v = 0;
    auto [end, ec] = std::from_chars(first, last, v);
    if (ec == std::errc::result_out_of_range) {
      pos_ = start;
      fail("integer out of range");
    }
    if (ec != std::errc() || end != last) {
      pos_ = start;
      fail("malformed number");
    }
    return Term::integer(v);
  }

  std::string_view text_;
  SymbolTable& symbols_;
  std::size_t pos_ = 0;
};

}  // namespace

ParsedAtom parse_atom(std::string_view text, SymbolTable& symbols) {
  return Reader(text, symbols).atom();
}

}  // namespace scenekb::engine::internal
