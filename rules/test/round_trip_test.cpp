// Property test: every fact the engine can hold is written by `eval` (as text and as JSON
// lines) in a form that reads back as exactly that fact: the same predicate, the same kinds
// of values and the same bits. The facts are random, over the awkward corners: symbols that
// are keywords, digits, quotes, backslashes, control characters, '#', ': ' and multi-byte
// UTF-8; integers at both ends of int64; doubles from random bit patterns (subnormals,
// huge, negative zero).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "scenekb/engine/engine.h"
#include "scenekb/engine/syntax.h"
#include "scenekb/rules/facts_file.h"

namespace scenekb::rules {
namespace {

using engine::Engine;
using engine::Term;

// A fact with its values as exact, engine-independent data.
using Value = std::tuple<int, std::int64_t, std::uint64_t, std::string>;  // kind, int, bits, name
using Fact = std::pair<std::string, std::vector<Value>>;

std::set<Fact> facts_of(const Engine& e) {
  std::set<Fact> out;
  for (engine::FactId f : e.facts()) {
    const engine::AtomView a = e.atom(f);
    Fact fact{e.predicate_name(a.predicate), {}};
    for (const Term& t : a.args) {
      if (t.is_symbol()) {
        fact.second.emplace_back(0, 0, 0, e.symbols().name(t.as_symbol()));
      } else if (t.is_int()) {
        fact.second.emplace_back(1, t.as_int(), 0, "");
      } else {
        fact.second.emplace_back(2, 0, std::bit_cast<std::uint64_t>(t.as_float()), "");
      }
    }
    out.insert(fact);
  }
  return out;
}

class RandomFacts {
 public:
  explicit RandomFacts(std::uint64_t seed) : rng_(seed) {}

  std::size_t pick(std::size_t n) {
    return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_);
  }

  std::string symbol() {
    static const std::vector<std::string> kSpecial = {
        "_",          "not",         "and",      "or",         "let",   "nan", "inf",
        "1",          "-1",          "1e5",      "",           "on(x)", "a b", "it's",
        "say \"hi\"", "back\\slash", "#comment", "key: value", "?x",    "$p",  "__x"};
    if (pick(3) == 0) return kSpecial[pick(kSpecial.size())];
    static const std::vector<std::string> kPieces = {"a",
                                                     "Z",
                                                     "_",
                                                     "7",
                                                     " ",
                                                     "'",
                                                     "\"",
                                                     "\\",
                                                     "\n",
                                                     "\t",
                                                     "\r",
                                                     "#",
                                                     ":",
                                                     "-",
                                                     "(",
                                                     ")",
                                                     ",",
                                                     "\x01",
                                                     "\x7f",
                                                     "\xc3\xa9" /* é */,
                                                     "\xe2\x82\xac" /* € */,
                                                     "\xf0\x9f\x98\x80" /* 😀 */};
    std::string s;
    const std::size_t n = pick(8);
    for (std::size_t i = 0; i < n; ++i) s += kPieces[pick(kPieces.size())];
    return s;
  }

  Term value(Engine& e) {
    switch (pick(6)) {
      case 0:
        return e.symbol(symbol());
      case 1: {
        static const std::int64_t kInts[] = {0, -1, 1, std::numeric_limits<std::int64_t>::min(),
                                             std::numeric_limits<std::int64_t>::max()};
        return Term::integer(kInts[pick(5)]);
      }
      case 2:
        return Term::integer(static_cast<std::int64_t>(rng_()));
      case 3: {
        static const double kDoubles[] = {
            0.0, -0.0, 1.0,        -2.5, 5e-324, 2.2250738585072014e-308, 1.7976931348623157e308,
            0.1, 1e21, 123456789.0};
        return Term::real(kDoubles[pick(10)]);
      }
      default: {
        double d = 0;
        do {
          d = std::bit_cast<double>(static_cast<std::uint64_t>(rng_()));
        } while (!std::isfinite(d));
        return Term::real(d);
      }
    }
  }

  std::string predicate() {
    static const std::vector<std::string> kNames = {"p",   "Pose", "on_top", "x9",   "_private",
                                                    "nan", "inf",  "create", "table"};
    return kNames[pick(kNames.size())];
  }

 private:
  std::mt19937_64 rng_;
};

// The text form inside a YAML facts file: a single-quoted YAML scalar, which YAML reads
// verbatim except that '' stands for '.
std::string yaml_single_quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    out += c;
    if (c == '\'') out += '\'';
  }
  return out + "'";
}

Engine random_engine(RandomFacts& r, std::size_t count) {
  Engine e;
  engine::Batch b;
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t arity = r.pick(4);
    const std::string name = r.predicate() + std::to_string(arity);
    engine::Atom a{e.predicate(name, static_cast<int>(arity)), {}};
    for (std::size_t k = 0; k < arity; ++k) a.args.push_back(r.value(e));
    b.assert_fact(std::move(a));
  }
  e.apply(b);
  return e;
}

class RoundTrip : public ::testing::TestWithParam<int> {};

TEST_P(RoundTrip, EvalOutputReadsBackAsTheSameFactsAsJsonAndAsText) {
  RandomFacts r(static_cast<std::uint64_t>(GetParam()));
  Engine original = random_engine(r, 200);
  const std::set<Fact> expected = facts_of(original);
  ASSERT_GT(expected.size(), 50U);

  std::string json;
  std::string yaml = "facts:\n";
  for (engine::FactId f : original.facts()) {
    json += to_json_line(original, original.atom(f)) + "\n";
    const std::string text = original.format(original.atom(f));
    yaml += "  - " + yaml_single_quoted(text) + "\n";
    // The engine's own parser reads its text form back too.
    Engine again;
    const engine::Atom parsed = again.parse_atom(text);
    ASSERT_EQ(again.format(parsed), text);
  }
  for (const auto& [name, text] : {std::pair{"facts.jsonl", json}, std::pair{"facts.yaml", yaml}}) {
    Diagnostics d;
    FactsFile read = parse_facts(name, text, d);
    ASSERT_FALSE(d.has_errors()) << name << ":\n" << format(d, SourceTexts{});
    Engine back;
    apply_facts(std::move(read), back);
    EXPECT_EQ(facts_of(back), expected) << name;
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, RoundTrip, ::testing::Range(1, 21));

}  // namespace
}  // namespace scenekb::rules
