// Bands derived from tests as they are written: squares, abs, min/max, sums of both facts'
// arguments, one-sided bounds from separate tests. A scan with a band must give exactly the
// facts of a full scan; these tests check that, and that the band really narrows the scan.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "test_support.h"

namespace scenekb::engine {
namespace {

using testing::in_facts;

Expr dx() { return ev("XA") - ev("XB"); }
Expr dy() { return ev("YA") - ev("YB"); }
Expr call(const char* f, std::vector<Expr> args) { return Expr::call(f, std::move(args)); }

// p(id, x, y, h) on a 30 x 30 grid 0.1 apart, h in {0.1, 0.2, 0.3}.
void load_field(Engine& engine) {
  for (int i = 0; i < 30; ++i) {
    for (int j = 0; j < 30; ++j) {
      engine.assert_fact(engine.parse_atom(
          "p(n" + std::to_string(i) + "_" + std::to_string(j) + ", " + std::to_string(i * 0.1) +
          ", " + std::to_string(j * 0.1) + ", " + std::to_string(0.1 * (1 + (i + j) % 3)) + ")"));
    }
  }
}

Rule pair_rule(const std::vector<Expr>& tests) {
  RuleBuilder b("pair");
  b.when("p", {var("A"), var("XA"), var("YA"), var("HA")})
      .when("p", {var("B"), var("XB"), var("YB"), var("HB")})
      .test(not_equal(ev("A"), ev("B")));
  for (const Expr& t : tests) b.test(t);
  return b.then("pair", {var("A"), var("B")});
}

struct Shape {
  const char* name;
  std::vector<Expr> tests;
};

std::vector<Shape> shapes() {
  return {
      {"squared distance", {dx() * dx() + dy() * dy() < 0.15 * 0.15}},
      {"pow", {call("pow", {dx(), 2}) + call("pow", {dy(), 2}) < 0.0225}},
      {"root of squares", {call("sqrt", {dx() * dx() + dy() * dy()}) < 0.15}},
      {"manhattan", {call("abs", {dx()}) + call("abs", {dy()}) < 0.15}},
      {"max", {call("max", {call("abs", {dx()}), call("abs", {dy()})}) < 0.15}},
      {"min of margins",
       {call("min", {0.15 - call("abs", {dx()}), 0.15 - call("abs", {dy()})}) > 0.0}},
      {"one-sided",
       {ev("XB") > ev("XA") - 0.15, ev("XB") < ev("XA") + 0.15, ev("YB") >= ev("YA") - 0.15,
        ev("YB") <= ev("YA") + 0.15}},
      {"scaled",
       {call("abs", {dx()}) / 0.15 < 1.0, call("abs", {2 * ev("YA") - 2 * ev("YB")}) < 0.3}},
      {"sum of the scanned fact's own arguments",
       {call("abs", {ev("XA") - (ev("XB") + ev("HB"))}) < 0.01, call("abs", {dy()}) < 0.01}},
  };
}

TEST(DerivedBands, EveryShapeGivesTheFactsOfAFullScanFromAFractionOfTheCandidates) {
  for (const Shape& shape : shapes()) {
    SCOPED_TRACE(shape.name);
    Engine banded = testing::engine_scanning_ranges_from(0);
    Engine full = testing::engine_scanning_ranges_from(1'000'000);
    banded.add_rule(pair_rule(shape.tests));
    full.add_rule(pair_rule(shape.tests));
    load_field(banded);
    load_field(full);
    EXPECT_EQ(in_facts(banded), in_facts(full));
    EXPECT_FALSE(banded.facts(*banded.find_predicate("pair")).empty());
    const std::uint64_t b = banded.stats(*banded.find_rule("pair")).candidates;
    const std::uint64_t f = full.stats(*full.find_rule("pair")).candidates;
    EXPECT_LT(b * 10, f) << b << " candidates banded, " << f << " full";
  }
}

// `abs(?xa - ?xb) < ?r`, ?r an argument of the fact known first: the band's width is read from
// it (scanning the other way, ?r is not known yet and bounds nothing). The width varies, so
// there is no grid of fixed cells: the scan walks a strip of columns, not the whole field.
TEST(DerivedBands, ALimitReadFromTheKnownFactBoundsTheScan) {
  Rule reach = RuleBuilder("reach")
                   .when("q", {var("A"), var("XA"), var("YA"), var("R")})
                   .when("p", {var("B"), var("XB"), var("YB"), var("HB")})
                   .test(call("abs", {dx()}) < ev("R") + 0.05)
                   .test(call("abs", {dy()}) < ev("R") + 0.05)
                   .then("reach", {var("A"), var("B")});
  Engine banded = testing::engine_scanning_ranges_from(0);
  Engine full = testing::engine_scanning_ranges_from(1'000'000);
  for (Engine* e : {&banded, &full}) {
    e->add_rule(reach);
    load_field(*e);
    for (int i = 0; i < 5; ++i) {
      e->assert_fact(e->parse_atom("q(r" + std::to_string(i) + ", " + std::to_string(0.5 * i) +
                                   ", 1.0, " + std::to_string(0.1 * i) + ")"));
    }
  }
  EXPECT_EQ(in_facts(banded), in_facts(full));
  EXPECT_FALSE(banded.facts(*banded.find_predicate("reach")).empty());
  const std::uint64_t b = banded.stats(*banded.find_rule("reach")).candidates;
  const std::uint64_t f = full.stats(*full.find_rule("reach")).candidates;
  EXPECT_LT(b * 3, f) << b << " candidates banded, " << f << " full";
}

// A sum of the scanned fact's arguments is an index key of its own: `?zb + ?hb` near ?za,
// the top of the block below, is found without walking every block.
TEST(DerivedBands, ASumOfTheScannedFactsArgumentsIsAnIndexKey) {
  auto tower = [](Engine& engine) {
    for (int i = 0; i < 400; ++i) {
      // Heights 0.05 and 0.03 alternate; z is the sum of the heights below.
      const int pair = i / 2;  // the blocks below come in pairs, 0.08 high
      const double z = pair * 0.08 + (i % 2) * 0.05;
      engine.assert_fact(engine.parse_atom("box(b" + std::to_string(i) + ", " + std::to_string(z) +
                                           ", " + (i % 2 ? "0.03" : "0.05") + ")"));
    }
  };
  Rule on = RuleBuilder("on")
                .when("box", {var("A"), var("ZA"), var("HA")})
                .when("box", {var("B"), var("ZB"), var("HB")})
                .test(call("abs", {ev("ZA") - (ev("ZB") + ev("HB"))}) < 0.001)
                .then("on", {var("A"), var("B")});
  Engine banded = testing::engine_scanning_ranges_from(0);
  Engine full = testing::engine_scanning_ranges_from(1'000'000);
  banded.add_rule(on);
  full.add_rule(on);
  tower(banded);
  tower(full);
  EXPECT_EQ(in_facts(banded), in_facts(full));
  EXPECT_EQ(banded.facts(*banded.find_predicate("on")).size(), 399U);
  const std::uint64_t b = banded.stats(*banded.find_rule("on")).candidates;
  const std::uint64_t f = full.stats(*full.find_rule("on")).candidates;
  EXPECT_LT(b * 20, f) << b << " candidates banded, " << f << " full";
}

// Two bands of constant width make a grid, a computed key as much as an argument: `?xb + ?hb`
// near ?xa and ?yb near ?ya visit the cells around the point, not a strip of the field.
TEST(DerivedBands, AComputedKeyAndAnArgumentMakeAGrid) {
  const Expr x_test = call("abs", {ev("XA") - (ev("XB") + ev("HB"))}) < 0.01;
  Engine grid = testing::engine_scanning_ranges_from(0);
  Engine strip = testing::engine_scanning_ranges_from(0);
  Engine full = testing::engine_scanning_ranges_from(1'000'000);
  grid.add_rule(pair_rule({x_test, call("abs", {dy()}) < 0.01}));
  strip.add_rule(pair_rule({x_test, call("cos", {dy()}) > std::cos(0.01)}));
  full.add_rule(pair_rule({x_test, call("abs", {dy()}) < 0.01}));
  for (Engine* e : {&grid, &strip, &full}) load_field(*e);
  EXPECT_EQ(in_facts(grid), in_facts(full));
  EXPECT_EQ(in_facts(strip), in_facts(full));
  const std::uint64_t g = grid.stats(*grid.find_rule("pair")).candidates;
  const std::uint64_t s = strip.stats(*strip.find_rule("pair")).candidates;
  EXPECT_LT(g * 3, s) << g << " candidates in the grid, " << s << " in the strip";
}

// Huge and cancelling arguments: the key ?xb + ?hb rounds (1e12 + -1e12 + 0.25), and the band
// must still hold every fact the test accepts.
TEST(DerivedBands, AComputedKeyThatRoundsStillFindsWhatTheTestAccepts) {
  Rule r = RuleBuilder("meets")
               .when("q", {var("A"), var("XA")})
               .when("p", {var("B"), var("XB"), var("HB")})
               .test(call("abs", {ev("XA") - (ev("XB") + ev("HB"))}) <= 1e-4)
               .then("meets", {var("A"), var("B")});
  Engine banded = testing::engine_scanning_ranges_from(0);
  Engine full = testing::engine_scanning_ranges_from(1'000'000);
  for (Engine* e : {&banded, &full}) {
    e->add_rule(r);
    e->assert_fact(e->parse_atom("p(big, 1e12, -999999999999.75)"));
    for (int i = 0; i < 50; ++i) {
      e->assert_fact(e->parse_atom("p(n" + std::to_string(i) + ", " + std::to_string(i) + ", 0)"));
    }
    e->assert_fact(e->parse_atom("q(a, 0.2500999)"));
    e->assert_fact(e->parse_atom("q(c, 7.00005)"));
  }
  EXPECT_EQ(in_facts(banded), in_facts(full));
  EXPECT_TRUE(banded.holds(banded.parse_atom("meets(c, n7)")));
}

// Three ways a band could lose what the test accepts through rounding (found by a hostile
// differential test): a variable that cancels across the comparison, one of the scanned
// fact that cancels within it, and a bound that is not a linear form (its margin must follow
// what it adds, 1e12 - 1e12 here, not its value, 0).
TEST(DerivedBands, CancellingTermsAndNonLinearBoundsLoseNothingToRounding) {
  struct Case {
    const char* name;
    Expr test;
    std::vector<std::string> facts;
  };
  const std::vector<Case> cases = {
      {"cancels across",
       ev("HA") + ev("YA") + ev("XB") <= ev("YA"),
       {"p(a, 0.0, 1e16, -2.0)", "p(b, 2.5, 0.0, 0.0)"}},
      {"cancels within",
       ev("XB") + ev("HB") - ev("HB") <= 0.0,
       {"p(c, 0.75, 0.0, -1e16)", "p(a, 0.0, 0.0, 0.0)"}},
      {"non-linear limit",
       call("abs", {dx()}) <= call("abs", {ev("HA")}),
       {"p(b, -3e-05, 0.0, 0.0)", "p(a, 1e12, 0.0, 1e12)"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    Engine banded = testing::engine_scanning_ranges_from(0);
    Engine full = testing::engine_scanning_ranges_from(1'000'000);
    for (Engine* e : {&banded, &full}) {
      e->add_rule(pair_rule({c.test}));
      for (const std::string& f : c.facts) e->assert_fact(e->parse_atom(f));
      for (int i = 0; i < 10; ++i) {
        e->assert_fact(e->parse_atom("p(f" + std::to_string(i) + ", " + std::to_string(100 + i) +
                                     ".0, 0.0, 0.0)"));
      }
    }
    EXPECT_EQ(in_facts(banded), in_facts(full));
  }
}

// Random tests built from every shape the analysis reads (and some it does not), over facts
// with integers, symbols, NaN and huge values, asserted, moved and retracted one by one: after
// each operation the engine that scans bands derives exactly what a full-scanning one does.
class RandomTest {
 public:
  explicit RandomTest(std::uint64_t seed) : rng_(seed) {}

  Expr test() {
    switch (pick(9)) {
      case 0:
        return magnitude() < limit();
      case 1:
        return limit() > magnitude() + magnitude();
      case 2:
        return call("max", {magnitude(), magnitude()}) <= limit();
      case 3:
        return difference() < limit();
      case 4:
        return difference() > -limit();
      case 5:
        return call("min", {limit() - magnitude(), limit() - magnitude()}) > 0.0;
      case 6:
        return call("hypot", {difference(), difference()}) < limit();
      case 7:
        return ev("HA") + ev("YA") + ev("XB") <= ev("YA");  // ?ya cancels
      default:
        return equal(ev("XB") + ev("HB"), ev("XA"));
    }
  }

 private:
  int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }
  Expr limit() {
    switch (pick(5)) {
      case 0:
        return ev("HA");
      case 1:
        return ev("HA") * 0.5 + 0.1;
      case 2:
        return call("abs", {ev("HA")}) - ev("YA");  // not a linear form
      default:
        return Expr(0.05 * (1 + pick(6)));
    }
  }
  Expr difference() {
    switch (pick(8)) {
      case 0:
        return dx();
      case 1:
        return ev("YB") - ev("YA");
      case 2:
        return dx() - 0.1;
      case 3:
        return ev("XA") - (ev("XB") + ev("HB"));
      case 4:
        return 2 * ev("XB") - 2 * ev("XA");
      case 5:
        return dy() / 3;
      case 6:
        return ev("XB") + ev("HB") - ev("HB");  // cancels within the scanned fact
      default:
        return call("cos", {dx()});  // no band from this one
    }
  }
  Expr magnitude() {
    Expr d = difference();
    switch (pick(4)) {
      case 0:
        return call("abs", {d});
      case 1:
        return d * d;
      case 2:
        return call("pow", {d, 2});
      default:
        return call("sqrt", {d * d});
    }
  }
  std::mt19937_64 rng_;
};

std::string random_value(std::mt19937_64& rng) {
  const int k = std::uniform_int_distribution<int>(0, 29)(rng);
  if (k == 0) return "here";  // a symbol where a number is expected
  if (k == 1) return "1e300";
  if (k == 3) return "1e16";
  if (k == 4) return "-1e16";
  if (k == 5) return "1e12";
  if (k == 2) return std::to_string(std::uniform_int_distribution<int>(-2, 2)(rng));  // an int
  return std::to_string(std::uniform_int_distribution<int>(-20, 20)(rng) * 0.05);
}

TEST(DerivedBands, RandomTestsOverRandomFactsAgreeWithAFullScanAfterEveryOperation) {
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    RandomTest gen(seed);
    std::vector<Expr> tests = {gen.test()};
    if (seed % 2 == 0) tests.push_back(gen.test());
    Engine banded = testing::engine_scanning_ranges_from(0);
    Engine full = testing::engine_scanning_ranges_from(1'000'000);
    banded.add_rule(pair_rule(tests));
    full.add_rule(pair_rule(tests));
    std::mt19937_64 rng(seed * 7919);
    std::vector<std::string> present(12);
    for (int op = 0; op < 80; ++op) {
      const std::size_t i = std::uniform_int_distribution<std::size_t>(0, present.size() - 1)(rng);
      std::string next = "p(o" + std::to_string(i) + ", " + random_value(rng) + ", " +
                         random_value(rng) + ", " + random_value(rng) + ")";
      for (Engine* e : {&banded, &full}) {
        Batch batch;
        if (!present[i].empty()) batch.retract_fact(e->parse_atom(present[i]));
        if (op % 5 != 4) batch.assert_fact(e->parse_atom(next));
        e->apply(batch);
      }
      present[i] = op % 5 != 4 ? next : "";
      ASSERT_EQ(in_facts(banded), in_facts(full))
          << "after operation " << op << ", test " << tests[0].to_string();
    }
  }
}

}  // namespace
}  // namespace scenekb::engine
