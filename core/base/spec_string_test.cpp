#include "cambench/base/spec_string.h"

#include <gtest/gtest.h>

namespace cambench {
namespace {

TEST(SpecStringTest, ParsesNamesAndParameters) {
  const Spec s = parse_spec(" threshold( pc = 1e-4 , dv=0.1 ) ");
  EXPECT_EQ(s.name, "threshold");
  ASSERT_EQ(s.params.size(), 2u);
  EXPECT_EQ(s.params[0].first, "pc");
  EXPECT_EQ(s.params[0].second, "1e-4");
  EXPECT_EQ(s.to_string(), "threshold(pc=1e-4,dv=0.1)");
  EXPECT_EQ(parse_spec("noop").to_string(), "noop");
  EXPECT_EQ(parse_spec("noop()").params.size(), 0u);
  EXPECT_EQ(parse_spec("drqn(model=models/drqn.json)").params[0].second, "models/drqn.json");
}

TEST(SpecStringTest, RejectsMalformedText) {
  for (const char* bad : {"", "(a=1)", "x(a=1", "x(a)", "x(a=)", "x(a=1,a=2)", "x(a=(1))", "x)", "a b"}) {
    EXPECT_THROW(parse_spec(bad), std::invalid_argument) << bad;
  }
}

TEST(SpecStringTest, SumsSplitOutsideParentheses) {
  const std::vector<Spec> terms = parse_spec_sum("j2+drag(cd=2.2,area_to_mass=1e+2)");
  ASSERT_EQ(terms.size(), 2u);
  EXPECT_EQ(terms[0].name, "j2");
  EXPECT_EQ(terms[1].params[1].second, "1e+2");
  EXPECT_THROW(parse_spec_sum("j2++drag"), std::invalid_argument);
}

TEST(SpecStringTest, UnknownParametersListTheValidOnes) {
  const Spec s = parse_spec("drag(cd=2,colour=red)");
  try {
    SpecParams params(s, {"cd", "area_to_mass"});
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'colour'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("valid: cd, area_to_mass"), std::string::npos);
  }
}

TEST(SpecStringTest, TypedAccessIsStrict) {
  const SpecParams p(parse_spec("x(a=1.5,b=7,c=nan,d=1.5x)"), {"a", "b", "c", "d", "e"});
  EXPECT_DOUBLE_EQ(p.get_double("a", 0.0), 1.5);
  EXPECT_EQ(p.get_integer("b", 0), 7);
  EXPECT_DOUBLE_EQ(p.get_double("e", 3.0), 3.0);
  EXPECT_THROW(p.get_double("c", 0.0), std::invalid_argument);
  EXPECT_THROW(p.get_double("d", 0.0), std::invalid_argument);
  EXPECT_THROW(p.get_integer("a", 0), std::invalid_argument);
  EXPECT_DOUBLE_EQ(parse_finite_double("+2.5", "x"), 2.5);
  EXPECT_THROW(parse_finite_double("inf", "x"), std::invalid_argument);
  EXPECT_THROW(parse_finite_double("", "x"), std::invalid_argument);
}

}  // namespace
}  // namespace cambench
