// ChangeSet: a self-contained, signed list of label changes.
#include <gtest/gtest.h>

#include "scenekb/engine/change_set.h"

namespace scenekb::engine {
namespace {

TEST(ChangeSet, StoresCopiesOfTheAtoms) {
  ChangeSet cs;
  std::vector<Term> args = {Term::integer(1), Term::real(2.5)};
  cs.add(FactId(3), true, PredicateId(0), args);
  args[0] = Term::integer(99);
  ASSERT_EQ(cs.size(), 1U);
  EXPECT_EQ(cs[0].atom.args[0], Term::integer(1));
  EXPECT_TRUE(cs.contains(Atom{PredicateId(0), {Term::integer(1), Term::real(2.5)}}, true));
  EXPECT_FALSE(cs.contains(Atom{PredicateId(0), {Term::integer(1), Term::real(2.5)}}, false));
}

TEST(ChangeSet, CountsEachSign) {
  ChangeSet cs;
  cs.add(FactId(1), true, PredicateId(0), {});
  cs.add(FactId(2), false, PredicateId(0), {});
  cs.add(FactId(3), false, PredicateId(1), {});
  EXPECT_EQ(cs.count_in(), 1U);
  EXPECT_EQ(cs.count_out(), 2U);
  std::size_t n = 0;
  for (Change c : cs) n += c.fact.valid() ? 1 : 0;
  EXPECT_EQ(n, 3U);
}

TEST(ChangeSet, ComposingCancelsAFactThatWentOutAndCameBack) {
  const std::vector<Term> a = {Term::integer(1)};
  const std::vector<Term> b = {Term::integer(2)};
  const std::vector<Term> c = {Term::integer(3)};
  ChangeSet first;
  first.add(FactId(1), false, PredicateId(0), a);  // a OUT
  first.add(FactId(2), false, PredicateId(0), b);  // b OUT
  ChangeSet second;
  second.add(FactId(7), true, PredicateId(0), a);  // a IN again, under another id
  second.add(FactId(8), true, PredicateId(0), c);  // c IN
  const ChangeSet net = ChangeSet::compose(first, second);
  ASSERT_EQ(net.size(), 2U);
  EXPECT_TRUE(net.contains(Atom{PredicateId(0), b}, false));
  EXPECT_TRUE(net.contains(Atom{PredicateId(0), c}, true));
  EXPECT_FALSE(net.contains(Atom{PredicateId(0), a}, true));
  EXPECT_FALSE(net.contains(Atom{PredicateId(0), a}, false));
}

TEST(ChangeSet, ComposingKeepsAtomsOfOtherPredicatesApart) {
  const std::vector<Term> a = {Term::integer(1)};
  ChangeSet first;
  first.add(FactId(1), false, PredicateId(0), a);
  ChangeSet second;
  second.add(FactId(2), true, PredicateId(1), a);
  EXPECT_EQ(ChangeSet::compose(first, second).size(), 2U);
}

}  // namespace
}  // namespace scenekb::engine
