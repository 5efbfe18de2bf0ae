// The lme4 formula parser and R's design-matrix coding (model_frame.hpp).
#include <gtest/gtest.h>

#include "analysis/csv.hpp"
#include "analysis/models/formula.hpp"
#include "analysis/models/model_frame.hpp"

namespace heritage::analysis::models {
namespace {

std::vector<std::string> labels(const TermList& t) {
  std::vector<std::string> out;
  for (const auto& term : t.terms) out.push_back(term.label());
  return out;
}

TEST(Formula, ExpandsStarAndOrdersTermsByDegree) {
  auto f = parse_formula("y ~ a*b + c + (1|g)");
  ASSERT_TRUE(f.ok()) << f.error().message();
  EXPECT_EQ(f->response, "y");
  EXPECT_TRUE(f->fixed.intercept);
  EXPECT_EQ(labels(f->fixed), (std::vector<std::string>{"a", "b", "c", "a:b"}));
  ASSERT_EQ(f->random.size(), 1u);
  EXPECT_EQ(f->random[0].text(), "(1 | g)");
  EXPECT_EQ(f->lme4_text(), "y ~ a + b + c + a:b + (1 | g)");
}

TEST(Formula, InteractionLabelsFollowFirstAppearance) {
  auto f = parse_formula("y ~ x*a");
  ASSERT_TRUE(f.ok());
  EXPECT_EQ(labels(f->fixed), (std::vector<std::string>{"x", "a", "x:a"}));
  auto g = parse_formula("y ~ b:a + a + b");
  ASSERT_TRUE(g.ok());
  EXPECT_EQ(labels(g->fixed), (std::vector<std::string>{"a", "b", "b:a"}));
}

TEST(Formula, InterceptRemovalAndPowers) {
  auto f = parse_formula("y ~ 0 + x");
  ASSERT_TRUE(f.ok());
  EXPECT_FALSE(f->fixed.intercept);
  auto g = parse_formula("y ~ x - 1");
  ASSERT_TRUE(g.ok());
  EXPECT_FALSE(g->fixed.intercept);
  EXPECT_EQ(labels(g->fixed), (std::vector<std::string>{"x"}));
  auto h = parse_formula("y ~ (a + b + c)^2 - a:c");
  ASSERT_TRUE(h.ok()) << h.error().message();
  EXPECT_EQ(labels(h->fixed), (std::vector<std::string>{"a", "b", "c", "a:b", "b:c"}));
  auto n = parse_formula("y ~ a/b");
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(labels(n->fixed), (std::vector<std::string>{"a", "a:b"}));
}

TEST(Formula, RandomTermsSlopesDoubleBarsAndNesting) {
  auto f = parse_formula("Reaction ~ Days + (Days|Subject)");
  ASSERT_TRUE(f.ok());
  ASSERT_EQ(f->random.size(), 1u);
  EXPECT_TRUE(f->random[0].effects.intercept);
  EXPECT_EQ(labels(f->random[0].effects), (std::vector<std::string>{"Days"}));
  auto d = parse_formula("y ~ x + (x||g)");
  ASSERT_TRUE(d.ok());
  ASSERT_EQ(d->random.size(), 2u);
  EXPECT_EQ(d->random[0].text(), "(1 | g)");
  EXPECT_EQ(d->random[1].text(), "(0 + x | g)");
  auto n = parse_formula("y ~ 1 + (1|g1/g2) + (1|h)");
  ASSERT_TRUE(n.ok());
  ASSERT_EQ(n->random.size(), 3u);
  EXPECT_EQ(n->random[0].group_label(), "g1");
  EXPECT_EQ(n->random[1].group_label(), "g1:g2");
  EXPECT_EQ(n->random[2].group_label(), "h");
  auto c = parse_formula("y ~ (0 + x | g1:g2)");
  ASSERT_TRUE(c.ok());
  EXPECT_FALSE(c->random[0].effects.intercept);
  EXPECT_EQ(c->fixed_text(), "y ~ 1");
  auto l = parse_formula("log(tct_s) ~ mode");
  ASSERT_TRUE(l.ok());
  EXPECT_EQ(l->response_transform, "log");
  EXPECT_EQ(l->response, "tct_s");
  EXPECT_EQ(l->variables(), (std::vector<std::string>{"tct_s", "mode"}));
}

TEST(Formula, BadFormulaNamesTheToken) {
  struct Case {
    const char* text;
    const char* needle;
  };
  for (const Case& c : {Case{"y ~ a + ) b", "')' at column 9"}, Case{"y ~ (1|g", "end of formula"},
                        Case{"y a", "'a' at column 3"}, Case{"y ~ a $ b", "'$' at column 7"},
                        Case{"y ~ a:(1|g)", "'|' at column 9"}, Case{"y ~ 2 + a", "'2' at column 5"},
                        Case{"y ~ f(x)", "'f' at column 5"}, Case{"y ~ a - b", "not in the formula"},
                        Case{"y ~ ", "nothing after"}, Case{"y ~ y + a", "response 'y'"}}) {
    auto f = parse_formula(c.text);
    ASSERT_FALSE(f.ok()) << c.text;
    EXPECT_EQ(f.error().kind, common::ErrorKind::bad_input);
    EXPECT_NE(f.error().message().find(c.needle), std::string::npos) << c.text << " -> " << f.error().message();
  }
}

DataFrame frame(const std::string& csv, std::vector<std::string> as_factor = {}) {
  auto t = parse_csv(csv, "d.csv");
  EXPECT_TRUE(t.ok());
  auto d = data_frame_from_csv(*t, {}, as_factor);
  EXPECT_TRUE(d.ok());
  return std::move(*d);
}

TEST(ModelFrame, TreatmentContrastsAndRNames) {
  const DataFrame d = frame(
      "y,temp,contact,x,g\n1,warm,no,0.5,1\n2,cold,yes,1.5,1\n3,warm,yes,2,2\n4,cold,no,3,2\n5,warm,no,4,3\n6,cold,yes,"
      "1,3\n");
  auto f = parse_formula("y ~ temp*contact + x + (1|g)");
  ASSERT_TRUE(f.ok());
  auto mf = build_model_frame(*f, d);
  ASSERT_TRUE(mf.ok()) << mf.error().message();
  EXPECT_EQ(mf->fixed.names,
            (std::vector<std::string>{"(Intercept)", "tempwarm", "contactyes", "x", "tempwarm:contactyes"}));
  EXPECT_EQ(mf->fixed.X(0, 1), 1.0);
  EXPECT_EQ(mf->fixed.X(1, 1), 0.0);
  EXPECT_EQ(mf->fixed.X(2, 4), 1.0);
  EXPECT_EQ(mf->fixed.X(3, 3), 3.0);
  ASSERT_EQ(mf->random.size(), 1u);
  EXPECT_EQ(mf->random[0].group.levels.size(), 3u);  // numeric grouping column used as a factor
  EXPECT_EQ(mf->random[0].effects.names, (std::vector<std::string>{"(Intercept)"}));
}

TEST(ModelFrame, IndicatorCodingWhereRWouldUseIt) {
  const DataFrame d = frame("y,a,b\n1,p,u\n2,q,u\n3,r,v\n4,p,v\n5,q,v\n6,r,u\n7,p,u\n");
  auto f = parse_formula("y ~ a + a:b");
  ASSERT_TRUE(f.ok());
  auto mf = build_model_frame(*f, d);
  ASSERT_TRUE(mf.ok());
  EXPECT_EQ(mf->fixed.names, (std::vector<std::string>{"(Intercept)", "aq", "ar", "ap:bv", "aq:bv", "ar:bv"}));
  auto g = parse_formula("y ~ 0 + a + b");
  ASSERT_TRUE(g.ok());
  auto mg = build_model_frame(*g, d);
  ASSERT_TRUE(mg.ok());
  EXPECT_EQ(mg->fixed.names, (std::vector<std::string>{"ap", "aq", "ar", "bv"}));
}

TEST(ModelFrame, NumericFactorLevelsSortNumericallyAndMissingRowsDrop) {
  const DataFrame d = frame("y,period,g\n1,10,a\n2,9,a\nNA,2,b\n4,2,b\n5,9,c\n", {"period"});
  auto f = parse_formula("y ~ period + (1|g)");
  ASSERT_TRUE(f.ok());
  auto mf = build_model_frame(*f, d);
  ASSERT_TRUE(mf.ok());
  EXPECT_EQ(mf->dropped_missing, 1u);
  EXPECT_EQ(mf->fixed.names, (std::vector<std::string>{"(Intercept)", "period9", "period10"}));
}

TEST(ModelFrame, DependentColumnsAreDroppedAndNamed) {
  const DataFrame d = frame("y,x,z\n1,1,2\n2,2,4\n3,3,6\n5,4,8\n");
  auto f = parse_formula("y ~ x + z");
  ASSERT_TRUE(f.ok());
  auto mf = build_model_frame(*f, d);
  ASSERT_TRUE(mf.ok());
  EXPECT_EQ(mf->fixed.names, (std::vector<std::string>{"(Intercept)", "x"}));
  EXPECT_EQ(mf->fixed.dropped, (std::vector<std::string>{"z"}));
}

// Regressions from fuzz/formula_fuzz.cpp (issue 17 item 5).
TEST(FormulaFuzzRegressions, AHugePowerSaturatesInsteadOfLooping) {
  // Found as a timeout: the power was a loop of that many rounds (and atoi overflowed).
  auto f = parse_formula("y ~ (a+b+c)^22222222222222222223 - 1");
  ASSERT_TRUE(f.ok()) << f.error().message();
  EXPECT_EQ(labels(f->fixed), (std::vector<std::string>{"a", "b", "c", "a:b", "a:c", "b:c", "a:b:c"}));
  auto zero = parse_formula("y ~ (a+b)^0");
  ASSERT_FALSE(zero.ok());
  EXPECT_NE(zero.error().message().find("invalid power"), std::string::npos) << zero.error().message();
}

TEST(FormulaFuzzRegressions, APowerOfAManyTermSumIsQuick) {
  // Found as a 23 s timeout: the power's rounds deduplicated terms by linear search.
  auto f = parse_formula("y ~ ( (a+bh+ghc+_+hb+hhhhhhh+gg)^9 -a+bhh+gc)^6 - 1");
  ASSERT_TRUE(f.ok()) << f.error().message();
  // As R's terms() (R 4.2): 507 terms, by degree 8 34 83 126 126 84 36 9 1
  // (every union of the base terms; 'a' comes only with a variable of the
  // first sum, so a, a:bhh, a:gc and a:bhh:gc never form).
  std::vector<int> by_degree(10, 0);
  for (const auto& t : f->fixed.terms) ++by_degree[t.variables.size()];
  EXPECT_EQ(by_degree, (std::vector<int>{0, 8, 34, 83, 126, 126, 84, 36, 9, 1}));
  EXPECT_FALSE(f->fixed.intercept);
}

TEST(FormulaFuzzRegressions, APowerKeepsTheBaseTermsOwnHighOrderTermsAsR) {
  // R: attr(terms(y ~ (a:b:c + d)^2), "term.labels") is d, a:b:c, a:b:c:d.
  auto f = parse_formula("y ~ (a:b:c + d)^2");
  ASSERT_TRUE(f.ok()) << f.error().message();
  EXPECT_EQ(labels(f->fixed), (std::vector<std::string>{"d", "a:b:c", "a:b:c:d"}));
}

TEST(FormulaFuzzRegressions, NonSyntacticNamesPrintBackquotedAndParseBack) {
  // Found as "an accepted formula's lme4_text parses": `a b` printed bare.
  auto f = parse_formula("`my y` ~ `a b` * c + (1 | `sub ject`)");
  ASSERT_TRUE(f.ok()) << f.error().message();
  EXPECT_EQ(f->response, "my y");
  EXPECT_EQ(f->lme4_text(), "`my y` ~ `a b` + c + `a b`:c + (1 | `sub ject`)");
  auto again = parse_formula(f->lme4_text());
  ASSERT_TRUE(again.ok()) << again.error().message();
  EXPECT_EQ(again->lme4_text(), f->lme4_text());
}

TEST(FormulaFuzzRegressions, ReprintingKeepsTheTermsAsVariableSets) {
  // As in R, an interaction's label follows its variables' first appearance,
  // which printing can change; the terms themselves stay the same.
  auto f = parse_formula("y ~ (a/b+c)^22 - 1");
  ASSERT_TRUE(f.ok()) << f.error().message();
  EXPECT_EQ(labels(f->fixed), (std::vector<std::string>{"a", "c", "a:b", "a:c", "a:b:c"}));
  auto again = parse_formula(f->lme4_text());
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(labels(again->fixed), (std::vector<std::string>{"a", "c", "a:b", "a:c", "a:c:b"}));
}

TEST(FormulaFuzzRegressions, DeepOrHugeFormulasAreRefusedNotOverflowed) {
  // Found as a stack overflow: a 13-variable product printed as 2^13 terms
  // whose parse tree was thousands of nodes deep.
  std::string sum = "y ~ x0";
  for (int i = 1; i < 3000; ++i) sum += " + x" + std::to_string(i);
  auto long_sum = parse_formula(sum);
  ASSERT_FALSE(long_sum.ok());
  EXPECT_EQ(long_sum.error().exit_code(), 2);
  EXPECT_EQ(long_sum.error().message().find('\n'), std::string::npos);
  auto nested = parse_formula("y ~ " + std::string(100, '(') + "a" + std::string(100, ')'));
  ASSERT_FALSE(nested.ok());
  EXPECT_NE(nested.error().message().find("nested"), std::string::npos) << nested.error().message();
  auto product10 = parse_formula("y ~ a*b*c*d*e*f*g*h*i*j");  // 1023 terms
  ASSERT_FALSE(product10.ok());
  EXPECT_NE(product10.error().message().find("512 terms"), std::string::npos) << product10.error().message();
  auto product9 = parse_formula("y ~ a*b*c*d*e*f*g*h*i");  // 511 terms: allowed, and it prints and parses back
  ASSERT_TRUE(product9.ok()) << product9.error().message();
  EXPECT_EQ(product9->fixed.terms.size(), 511u);
  EXPECT_TRUE(parse_formula(product9->lme4_text()).ok());
}

TEST(ModelFrame, BadInputNamesTheColumnOrLine) {
  const DataFrame d = frame("y,a\n1,p\n-1,q\n");
  auto f = parse_formula("log(y) ~ a");
  ASSERT_TRUE(f.ok());
  auto mf = build_model_frame(*f, d);
  ASSERT_FALSE(mf.ok());
  EXPECT_NE(mf.error().message().find("line 3"), std::string::npos) << mf.error().message();
  auto g = parse_formula("y ~ nope");
  ASSERT_TRUE(g.ok());
  auto mg = build_model_frame(*g, d);
  ASSERT_FALSE(mg.ok());
  EXPECT_NE(mg.error().message().find("'nope'"), std::string::npos);
  auto h = parse_formula("a ~ y");
  ASSERT_TRUE(h.ok());
  EXPECT_FALSE(build_model_frame(*h, d).ok());
}

}  // namespace
}  // namespace heritage::analysis::models
