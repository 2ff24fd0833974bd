#include "scenekb/engine/syntax.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace scenekb::engine {

namespace {

bool ident_start(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool ident_char(char c) { return ident_start(c) || (c >= '0' && c <= '9'); }
bool digit(char c) { return c >= '0' && c <= '9'; }

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// A byte as two lower-case hex digits, as the rule language's `\x` escape writes it.
std::string hex_digits(unsigned char c) {
  static constexpr std::string_view kHex = "0123456789abcdef";
  return {kHex[c >> 4U], kHex[c & 0xFU]};
}

}  // namespace

bool is_identifier(std::string_view text) {
  if (text.empty() || !ident_start(text.front())) return false;
  for (char c : text) {
    if (!ident_char(c)) return false;
  }
  return true;
}

bool is_reserved_name(std::string_view name) { return name.starts_with("__"); }

bool is_keyword(std::string_view word) {
  return word == "_" || word == "and" || word == "or" || word == "not" || word == "let";
}

bool is_predicate_name(std::string_view name) { return predicate_name_problem(name).empty(); }

std::string predicate_name_problem(std::string_view name) {
  if (name.empty()) return "a predicate needs a name";
  if (!is_identifier(name)) {
    return "'" + std::string(name) +
           "' is not a predicate name: use letters, digits and '_', starting with a letter";
  }
  if (is_reserved_name(name)) {
    return "'" + std::string(name) + "': names beginning with '__' are reserved for the engine";
  }
  if (is_keyword(name)) return "'" + std::string(name) + "' is a keyword, not a predicate name";
  return {};
}

int infix_precedence(std::string_view op) {
  if (op == "or") return 1;
  if (op == "and") return 2;
  if (op == "<" || op == "<=" || op == ">" || op == ">=" || op == "==" || op == "!=") return 4;
  if (op == "+" || op == "-") return 5;
  if (op == "*" || op == "/") return 6;
  return 0;
}

std::string quote_symbol(std::string_view name) {
  if (is_identifier(name) && !is_keyword(name)) return std::string(name);
  std::string out = "'";
  for (char c : name) {
    switch (c) {
      case '\\':
        out += "\\\\";
        break;
      case '\'':
        out += "\\'";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) {
          out += "\\x" + hex_digits(static_cast<unsigned char>(c));
        } else {
          out += c;
        }
    }
  }
  return out + "'";
}

NumberText scan_number(std::string_view text) {
  const std::string_view s = text;
  NumberText n;
  std::size_t i = 0;
  while (i < s.size() && digit(s[i])) ++i;
  if (i < s.size() && s[i] == '.') {
    n.is_float = true;
    ++i;
    while (i < s.size() && digit(s[i])) ++i;
  }
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    std::size_t j = i + 1;
    if (j < s.size() && (s[j] == '+' || s[j] == '-')) ++j;
    if (j < s.size() && digit(s[j])) {
      n.is_float = true;
      i = j;
      while (i < s.size() && digit(s[i])) ++i;
    }
  }
  n.length = i;
  if (i < s.size() && ident_char(s[i])) {
    n.length = i + 1;
    n.error = "malformed number";
    return n;
  }
  if (!n.is_float) {
    for (std::size_t k = 0; k < i; ++k) {
      const auto d = static_cast<std::uint64_t>(s[k] - '0');
      if (n.magnitude > (std::numeric_limits<std::uint64_t>::max() - d) / 10) {
        n.beyond_64_bits = true;
        n.error = "integer out of range (integers have 64 bits)";
        return n;
      }
      n.magnitude = n.magnitude * 10 + d;
    }
    return n;
  }
  // strtod rounds correctly and tells overflow (an infinity) from underflow (the nearest
  // double, kept: to_chars writes subnormals such as 5e-324, which must read back).
  const std::string digits(s.substr(0, i));
  errno = 0;
  n.value = std::strtod(digits.c_str(), nullptr);
  if (!std::isfinite(n.value)) n.error = "number out of range (beyond a double's range)";
  return n;
}

std::optional<std::int64_t> signed_integer(std::uint64_t magnitude, bool negative) {
  constexpr auto kMax = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
  if (!negative) {
    if (magnitude > kMax) return std::nullopt;
    return static_cast<std::int64_t>(magnitude);
  }
  if (magnitude > kMax + 1) return std::nullopt;
  if (magnitude == kMax + 1) return std::numeric_limits<std::int64_t>::min();
  return -static_cast<std::int64_t>(magnitude);
}

QuotedText scan_quoted(std::string_view text) {
  const std::string_view s = text;
  QuotedText q;
  const char quote = s.front();
  std::size_t i = 1;
  while (true) {
    if (i >= s.size()) {
      q.error = "unterminated quoted symbol";
      q.error_at = 0;
      return q;
    }
    const char c = s[i];
    if (c == quote) {
      q.length = i + 1;
      return q;
    }
    if (c != '\\') {
      q.value += c;
      ++i;
      continue;
    }
    if (i + 1 >= s.size()) {
      q.error = "unterminated quoted symbol";
      q.error_at = 0;
      return q;
    }
    const char e = s[i + 1];
    switch (e) {
      case '\\':
      case '\'':
      case '"':
        q.value += e;
        i += 2;
        continue;
      case 'n':
        q.value += '\n';
        i += 2;
        continue;
      case 't':
        q.value += '\t';
        i += 2;
        continue;
      case 'r':
        q.value += '\r';
        i += 2;
        continue;
      case 'x': {
        const int hi = i + 2 < s.size() ? hex_value(s[i + 2]) : -1;
        const int lo = i + 3 < s.size() ? hex_value(s[i + 3]) : -1;
        if (hi < 0 || lo < 0 || hi >= 8) {
          q.error = "'\\x' takes two hex digits of an ASCII code, 00 to 7f";
          q.error_at = i;
          return q;
        }
        q.value += static_cast<char>(hi * 16 + lo);
        i += 4;
        continue;
      }
      default:
        q.error =
            std::string("unknown escape '\\") + e + "' (known: \\\\ \\' \\\" \\n \\t \\r \\xHH)";
        q.error_at = i;
        return q;
    }
  }
}

std::string escape_controls(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto b = static_cast<unsigned char>(c);
    if (b < 0x20 || b == 0x7F) {
      out += "\\x" + hex_digits(b);
    } else {
      out += c;
    }
  }
  return out;
}

std::optional<std::size_t> invalid_utf8_at(std::string_view text) {
  const std::string_view s = text;
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      ++i;
      continue;
    }
    std::size_t extra = 0;
    std::uint32_t code = 0;
    if ((c & 0xE0) == 0xC0) {
      extra = 1;
      code = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      extra = 2;
      code = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      extra = 3;
      code = c & 0x07;
    } else {
      return i;
    }
    if (i + extra >= s.size()) return i;
    for (std::size_t k = 1; k <= extra; ++k) {
      const auto d = static_cast<unsigned char>(s[i + k]);
      if ((d & 0xC0) != 0x80) return i;
      code = (code << 6) | (d & 0x3F);
    }
    // Overlong forms, surrogates and code points past U+10FFFF are not UTF-8.
    static constexpr std::uint32_t kMin[] = {0, 0x80, 0x800, 0x10000};
    if (code < kMin[extra] || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return i;
    i += extra + 1;
  }
  return std::nullopt;
}

}  // namespace scenekb::engine
