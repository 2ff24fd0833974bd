// The lexical rules every text form of facts shares: the rule language, facts files, the
// command line and Engine::parse_atom/format. (What YAML allows of a file's bytes is the rule
// language's: rules/yaml_text.h.) Writing a fact and reading it back gives the
// same fact; these functions are where that is decided.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace scenekb::engine {

/// `[A-Za-z_][A-Za-z0-9_]*`.
[[nodiscard]] bool is_identifier(std::string_view text);

/// Names beginning with `__` belong to the engine (the auxiliary predicates it makes for
/// negations); no rule, fact or query from outside may use them.
[[nodiscard]] bool is_reserved_name(std::string_view name);

/// Words with a meaning of their own in the rule language: `and`, `or`, `not`, `let`, and the
/// wildcard `_`. A symbol spelled like one is written quoted; no predicate may be named so.
[[nodiscard]] bool is_keyword(std::string_view word);

/// A name a predicate may have: an identifier that is neither a keyword nor reserved.
[[nodiscard]] bool is_predicate_name(std::string_view name);

/// Why `name` cannot name a predicate, or empty if it can.
[[nodiscard]] std::string predicate_name_problem(std::string_view name);

/// How tightly an infix operator binds, as the rule language parses it: `or` 1, `and` 2,
/// comparisons 4 (which do not chain), `+ -` 5, `* /` 6; 0 for anything else. Writers use it
/// to put parentheses exactly where reading needs them.
[[nodiscard]] int infix_precedence(std::string_view op);

/// A symbol as text: bare if it is an identifier and not a keyword, else in single quotes with
/// `\\`, `\'`, `\n`, `\t`, `\r` and `\xHH` (other control bytes) escaped.
[[nodiscard]] std::string quote_symbol(std::string_view name);

/// A number as written, without its sign: digits, an optional fraction `.digits`, an optional
/// exponent `e[+-]digits`. An integer keeps its magnitude (so that `-9223372036854775808`
/// can be read); a float is a double, and one too large for a double is an error (one too
/// small becomes the nearest double, possibly 0, as `5e-324` must read back).
struct NumberText {
  bool is_float = false;
  std::uint64_t magnitude = 0;  // !is_float
  bool beyond_64_bits = false;  // !is_float: the digits do not fit in 64 bits
  double value = 0;             // is_float
  std::size_t length = 0;       // characters read
  std::string error;            // set if the text is not a well-formed, representable number
};

/// Reads the number at the start of `text`, which begins with a digit or a '.' and a digit.
[[nodiscard]] NumberText scan_number(std::string_view text);

/// `magnitude` with a sign, if it is an int64: up to 2^63 - 1, or 2^63 when negative.
[[nodiscard]] std::optional<std::int64_t> signed_integer(std::uint64_t magnitude, bool negative);

/// A quoted symbol as written: its unescaped name and the characters it took, quotes included.
struct QuotedText {
  std::string value;
  std::size_t length = 0;
  std::string error;         // unterminated, or an unknown escape
  std::size_t error_at = 0;  // offset of the problem
};

/// Reads the quoted symbol at the start of `text` (`'...'` or `"..."`), undoing the escapes
/// quote_symbol writes.
[[nodiscard]] QuotedText scan_quoted(std::string_view text);

/// `text` with its control characters (below U+0020, and DEL) written `\xHH`, the rest as it
/// is: for text from outside (a provenance's source name) printed where a control character
/// would act on a terminal.
[[nodiscard]] std::string escape_controls(std::string_view text);

/// The offset of the first byte of `text` that is not part of well-formed UTF-8, if any.
[[nodiscard]] std::optional<std::size_t> invalid_utf8_at(std::string_view text);

}  // namespace scenekb::engine
