// Property tests of the rule language over random rule sets (with recursion and negation):
// a rule set written as text and the same set built with the C++ API give the same facts, and
// reloading set A then set B gives the same facts as loading B fresh.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <set>

#include "scenekb/engine/engine.h"
#include "scenekb/rules/facts_file.h"
#include "scenekb/rules/live_rules.h"
#include "scenekb/rules/rule_set.h"

namespace scenekb::rules {
namespace {

// Base predicates b0..b2 (arity 2, 1, 2) over the symbols s0..s3; derived predicates d0..d3
// (arity 1 or 2). A rule for d_i reads base predicates and d_j with j <= i (so d_i may be
// recursive), and negates only base predicates or d_j with j < i, so every set is stratified.
// A body reads only derived predicates some earlier rule derives.
struct Literal {
  bool negated = false;
  bool test = false;  // ?x != ?y
  std::string predicate;
  std::vector<std::string> args;  // variable names, or "_", or symbol constants "s0".."s3"
};

struct RandomRule {
  std::string name;
  std::string head;
  std::vector<std::string> head_args;
  std::vector<Literal> body;
};

const std::vector<std::pair<std::string, int>> kBase = {{"b0", 2}, {"b1", 1}, {"b2", 2}};
const std::vector<int> kDerivedArity = {1, 2, 1, 2};

std::vector<RandomRule> random_rules(std::mt19937& rng) {
  auto pick = [&](int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); };
  const std::vector<std::string> vars = {"X", "Y", "Z"};
  std::vector<RandomRule> rules;
  std::vector<int> derived;  // heads of the rules so far: a body may read only those
  const int count = 3 + pick(5);
  for (int r = 0; r < count; ++r) {
    RandomRule rule;
    const int d = pick(4);
    rule.name = "r" + std::to_string(r);
    rule.head = "d" + std::to_string(d);
    std::set<std::string> bound;
    const int positives = 1 + pick(2);
    for (int p = 0; p < positives; ++p) {
      Literal l;
      int arity = 0;
      std::vector<int> readable;  // d_j with j <= d: recursion, but no cycle through a 'not'
      for (int j : derived) {
        if (j <= d) readable.push_back(j);
      }
      if (!readable.empty() && pick(3) == 0) {
        const int j = readable[static_cast<std::size_t>(pick(static_cast<int>(readable.size())))];
        l.predicate = "d" + std::to_string(j);
        arity = kDerivedArity[static_cast<std::size_t>(j)];
      } else {
        const auto& [name, a] = kBase[static_cast<std::size_t>(pick(3))];
        l.predicate = name;
        arity = a;
      }
      for (int a = 0; a < arity; ++a) {
        const int k = pick(5);
        if (k < 3) {
          l.args.push_back(vars[static_cast<std::size_t>(k)]);
          bound.insert(vars[static_cast<std::size_t>(k)]);
        } else if (k == 3) {
          l.args.push_back("_");
        } else {
          l.args.push_back("s" + std::to_string(pick(4)));
        }
      }
      rule.body.push_back(l);
    }
    std::vector<std::string> usable(bound.begin(), bound.end());
    if (usable.empty()) {  // make sure the head has something to name
      rule.body[0].predicate = "b1";
      rule.body[0].args = {"X"};
      usable = {"X"};
    }
    auto any_bound = [&] {
      return usable[static_cast<std::size_t>(pick(static_cast<int>(usable.size())))];
    };
    if (pick(2) == 0) {  // a negation of a base or lower derived predicate
      Literal n;
      n.negated = true;
      int arity = 0;
      std::vector<int> lower;
      for (int j : derived) {
        if (j < d) lower.push_back(j);
      }
      if (!lower.empty() && pick(2) == 0) {
        const int j = lower[static_cast<std::size_t>(pick(static_cast<int>(lower.size())))];
        n.predicate = "d" + std::to_string(j);
        arity = kDerivedArity[static_cast<std::size_t>(j)];
      } else {
        const auto& [name, a] = kBase[static_cast<std::size_t>(pick(3))];
        n.predicate = name;
        arity = a;
      }
      for (int a = 0; a < arity; ++a) n.args.push_back(pick(3) == 0 ? "_" : any_bound());
      rule.body.push_back(n);
    }
    if (usable.size() >= 2 && pick(3) == 0) {
      Literal t;
      t.test = true;
      t.args = {usable[0], usable[1]};
      rule.body.push_back(t);
    }
    for (int a = 0; a < kDerivedArity[static_cast<std::size_t>(d)]; ++a)
      rule.head_args.push_back(any_bound());
    rules.push_back(rule);
    derived.push_back(d);
  }
  return rules;
}

bool is_variable(const std::string& a) { return a == "X" || a == "Y" || a == "Z"; }

std::string arg_text(const std::string& a) { return is_variable(a) ? "?" + a : a; }

std::string call_text(const std::string& p, const std::vector<std::string>& args) {
  std::string s = p + "(";
  for (std::size_t i = 0; i < args.size(); ++i) s += (i ? ", " : "") + arg_text(args[i]);
  return s + ")";
}

std::string as_yaml(const std::vector<RandomRule>& rules) {
  std::string s =
      "version: 1\npredicates:\n  b0: [symbol, symbol]\n  b1: [symbol]\n  b2: [symbol, "
      "symbol]\nrules:\n";
  for (const RandomRule& r : rules) {
    s += "  " + r.name + ":\n    when:\n";
    for (const Literal& l : r.body) {
      if (l.test) {
        s += "      - ?" + l.args[0] + " != ?" + l.args[1] + "\n";
      } else {
        s += std::string("      - ") + (l.negated ? "not " : "") + call_text(l.predicate, l.args) +
             "\n";
      }
    }
    s += "    then: " + call_text(r.head, r.head_args) + "\n";
  }
  return s;
}

std::vector<engine::PatternArg> api_args(const std::vector<std::string>& args) {
  std::vector<engine::PatternArg> out;
  for (const std::string& a : args) {
    if (is_variable(a)) {
      out.push_back(engine::var(a));
    } else if (a == "_") {
      out.push_back(engine::any());
    } else {
      out.emplace_back(engine::sym(a));
    }
  }
  return out;
}

void add_with_api(const std::vector<RandomRule>& rules, engine::Engine& e) {
  for (const RandomRule& r : rules) {
    engine::RuleBuilder b(r.name);
    for (const Literal& l : r.body) {
      if (l.test) {
        b.test(engine::not_equal(engine::ev(l.args[0]), engine::ev(l.args[1])));
      } else if (l.negated) {
        b.unless(l.predicate, api_args(l.args));
      } else {
        b.when(l.predicate, api_args(l.args));
      }
    }
    e.add_rule(b.then(r.head, api_args(r.head_args)));
  }
}

std::set<std::string> in_set(const engine::Engine& e) {
  std::set<std::string> out;
  for (engine::FactId f : e.facts()) {
    const std::string s = e.format(e.atom(f));
    if (!s.starts_with("__")) out.insert(s);
  }
  return out;
}

std::string random_premise(std::mt19937& rng) {
  auto pick = [&](int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); };
  const auto& [name, arity] = kBase[static_cast<std::size_t>(pick(3))];
  std::string s = name + "(";
  for (int a = 0; a < arity; ++a) s += (a ? ", s" : "s") + std::to_string(pick(4));
  return s + ")";
}

TEST(RulePropertyTest, TextAndTheCppApiGiveTheSameFactsOverRandomRuleSetsAndPremises) {
  int compared = 0;
  for (unsigned seed = 1; seed <= 60; ++seed) {
    std::mt19937 rng(seed);
    const std::vector<RandomRule> rules = random_rules(rng);
    const std::string text = as_yaml(rules);
    LoadResult loaded = load_rule_text("random.yaml", text);
    ASSERT_TRUE(loaded.rules) << "seed " << seed << "\n"
                              << text << format(loaded.diagnostics, loaded.sources);
    engine::Engine from_text;
    loaded.rules->install(from_text);
    engine::Engine from_api;
    from_api.predicate("b0", 2);
    from_api.predicate("b1", 1);
    from_api.predicate("b2", 2);
    add_with_api(rules, from_api);
    for (int op = 0; op < 60; ++op) {
      const std::string premise = random_premise(rng);
      const bool retract = std::uniform_int_distribution<int>(0, 2)(rng) == 0;
      for (engine::Engine* e : {&from_text, &from_api}) {
        const engine::Atom a = e->parse_atom(premise);
        if (retract) {
          e->retract_fact(a);
        } else {
          e->assert_fact(a);
        }
      }
      ASSERT_EQ(in_set(from_text), in_set(from_api)) << "seed " << seed << " op " << op << "\n"
                                                     << text;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 60 * 60);
}

TEST(RulePropertyTest, ReloadingAThenBGivesTheSameFactsAsLoadingBFresh) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "scenekb_reload_property";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "rules.yaml").string();
  for (unsigned seed = 1; seed <= 60; ++seed) {
    std::mt19937 rng(static_cast<std::mt19937::result_type>(seed) * 7919U);
    const std::string a = as_yaml(random_rules(rng));
    const std::string b = as_yaml(random_rules(rng));
    std::vector<std::string> premises;
    premises.reserve(25);
    for (int i = 0; i < 25; ++i) premises.push_back(random_premise(rng));

    engine::Engine reloaded;
    LiveRules live(reloaded);
    std::ofstream(path) << a;
    ASSERT_TRUE(live.load({path}).applied) << a;
    for (const std::string& p : premises) reloaded.assert_fact(reloaded.parse_atom(p));
    std::ofstream(path) << b;
    LiveRules::Result r = live.load({path});
    ASSERT_TRUE(r.applied) << b << format(r.diagnostics, r.sources);

    engine::Engine fresh;
    LiveRules fresh_live(fresh);
    ASSERT_TRUE(fresh_live.load({path}).applied);
    for (const std::string& p : premises) fresh.assert_fact(fresh.parse_atom(p));
    ASSERT_EQ(in_set(reloaded), in_set(fresh)) << "seed " << seed << "\nA:\n" << a << "B:\n" << b;
  }
  std::filesystem::remove_all(dir);
}

// --- Reloads under traffic -------------------------------------------------------------------
// The random rule sets above, over premises of which some are functional (b0 with key 1, pos
// with key 1, cell with key 2), with events firing two updates each, fed as facts files (the
// path a user takes) and reloaded between operations. After every operation the engine must
// equal a fresh one: for a batch, one given the premises of an independent model of batch
// semantics; for an event, one given the premises before it and the same event; for a reload,
// one loading the new rules with the same premises. Premises are compared too.

const char* const kTrafficVocabulary = R"(version: 1
predicates:
  b0: {args: [symbol, symbol], key: 1}
  b1: [symbol]
  b2: [symbol, symbol]
  pos: {args: [symbol, number], key: 1}
  cell: {args: [symbol, symbol, number], key: 2}
events:
  seen: [symbol]
updates:
  seen_moves:
    on: seen(?o)
    when: pos(?o, ?x)
    do: pos(?o) += 1
  seen_clears:
    on: seen(?o)
    do: forget b2(?o, _)
)";

std::string traffic_yaml(const std::vector<RandomRule>& rules) {
  const std::string base = as_yaml(rules);
  return kTrafficVocabulary + base.substr(base.find("rules:\n"));
}

struct State {
  std::set<std::string> in;
  std::set<std::string> premises;
  friend bool operator==(const State&, const State&) = default;
};

State state_of(const engine::Engine& e) {
  State s;
  for (engine::FactId f : e.facts()) {
    const std::string text = e.format(e.atom(f));
    s.in.insert(text);
    if (e.is_premise(f)) s.premises.insert(text);
  }
  return s;
}

// A random premise of any of the five predicates, as JSON and as text.
std::pair<std::string, std::string> random_traffic_premise(std::mt19937& rng) {
  auto pick = [&](int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); };
  const std::string o = "s" + std::to_string(pick(4));
  const std::string p = "s" + std::to_string(pick(4));
  const std::string n = std::to_string(pick(3));
  switch (pick(5)) {
    case 0:
      return {"{\"pred\": \"b0\", \"args\": [\"" + o + "\", \"" + p + "\"]}",
              "b0(" + o + ", " + p + ")"};
    case 1:
      return {"{\"pred\": \"b1\", \"args\": [\"" + o + "\"]}", "b1(" + o + ")"};
    case 2:
      return {"{\"pred\": \"b2\", \"args\": [\"" + o + "\", \"" + p + "\"]}",
              "b2(" + o + ", " + p + ")"};
    case 3:
      return {"{\"pred\": \"pos\", \"args\": [\"" + o + "\", " + n + "]}",
              "pos(" + o + ", " + n + ")"};
    default:
      return {"{\"pred\": \"cell\", \"args\": [\"" + o + "\", \"" + p + "\", " + n + "]}",
              "cell(" + o + ", " + p + ", " + n + ")"};
  }
}

// The key of a premise under its declaration: `pos(s1, 2)` -> `pos(s1,`; non-functional: all.
std::string key_of(const std::string& text) {
  const std::size_t open = text.find('(');
  const std::string name = text.substr(0, open);
  const int key = name == "b0" || name == "pos" ? 1 : name == "cell" ? 2 : -1;
  if (key < 0) return text;
  std::size_t at = open;
  for (int i = 0; i < key; ++i) at = text.find(',', at + 1);
  return text.substr(0, at + 1);
}

State fresh_state(const std::string& rules_path, const std::set<std::string>& premises,
                  const std::optional<std::string>& event) {
  engine::Engine fresh;
  LiveRules live(fresh);
  if (!live.load({rules_path}).applied) return {};
  engine::Batch b;
  for (const std::string& p : premises) b.assert_fact(fresh.parse_atom(p));
  fresh.apply(b);
  if (event) fresh.fire(fresh.parse_atom(*event));
  return state_of(fresh);
}

TEST(RulePropertyTest, ReloadsUnderTrafficOfFunctionalBatchesAndEventsMatchAFreshEngine) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "scenekb_traffic";
  std::filesystem::create_directories(dir);
  const std::string rules_path = (dir / "rules.yaml").string();
  const std::string facts_path = (dir / "facts.jsonl").string();
  int batches = 0;
  int events = 0;
  int reloads = 0;
  for (unsigned seed = 1; seed <= 40; ++seed) {
    std::mt19937 rng(static_cast<std::mt19937::result_type>(seed) * 104729U);
    auto pick = [&](int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); };
    std::ofstream(rules_path) << traffic_yaml(random_rules(rng));
    engine::Engine e;
    LiveRules live(e);
    ASSERT_TRUE(live.load({rules_path}).applied);
    std::set<std::string> model;  // premises, by an independent model of batch semantics
    for (int op = 0; op < 40; ++op) {
      const int kind = pick(6);
      std::optional<std::string> event;
      if (kind < 3) {  // a batch, mixing every functional predicate
        std::string jsonl;
        const int n = 1 + pick(12);
        for (int i = 0; i < n; ++i) {
          auto [json, text] = random_traffic_premise(rng);
          jsonl += json + "\n";
          const std::string key = key_of(text);
          std::erase_if(model, [&](const std::string& m) { return m.starts_with(key); });
          model.insert(text);
        }
        Diagnostics d;
        FactsFile facts = parse_facts(facts_path, jsonl, d);
        ASSERT_FALSE(d.has_errors()) << format(d, SourceTexts{});
        apply_facts(std::move(facts), e);
        ++batches;
      } else if (kind < 5) {  // an event: two updates, both on the state before it
        event = "seen(s" + std::to_string(pick(4)) + ")";
        const std::set<std::string> before = state_of(e).premises;
        e.fire(e.parse_atom(*event));
        ASSERT_EQ(state_of(e), fresh_state(rules_path, before, event))
            << "seed " << seed << " op " << op << " " << *event;
        model = state_of(e).premises;
        ++events;
        continue;
      } else {  // a reload to another random rule set
        std::ofstream(rules_path) << traffic_yaml(random_rules(rng));
        LiveRules::Result r = live.load({rules_path});
        ASSERT_TRUE(r.applied) << format(r.diagnostics, r.sources);
        ++reloads;
      }
      const State now = state_of(e);
      ASSERT_EQ(now.premises, model) << "seed " << seed << " op " << op;
      ASSERT_EQ(now, fresh_state(rules_path, model, std::nullopt))
          << "seed " << seed << " op " << op;
    }
  }
  EXPECT_GT(batches, 500);
  EXPECT_GT(events, 300);
  EXPECT_GT(reloads, 150);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace scenekb::rules
