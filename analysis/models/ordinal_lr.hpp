// The likelihood-ratio test of a fixed term of a cumulative link (mixed)
// model, as R's anova(m0, m1) of two ordinal::clm / clmm fits: both models
// are fitted by maximum likelihood (the Laplace likelihood for clmm) with
// fit_clm / fit_clmm on the same rows (those the model with every term
// uses) and the same flexible thresholds and random intercept; LR =
// 2 (logLik(m1) - logLik(m0)), df = the number of coefficients the term
// adds to the design, p = P(chi-squared(df) > LR) from Boost.Math.
//
// The two models respect marginality (Type II, as car::Anova tests a term of
// a clm): m1 has every term of the formula that does not contain the tested
// one, plus the term; m0 the same without it. For `y ~ a * b + (1|g)` the
// test of a compares y ~ a + b with y ~ b, that of a:b compares y ~ a * b
// with y ~ a + b. (A model that keeps a:b but drops a spans the same space
// in R's coding, so it would test nothing.) A term is named as in the
// formula or with its variables in any order ("b:a" finds a:b).
#pragma once

#include <nlohmann/json.hpp>

#include <ostream>
#include <string>
#include <vector>

#include "analysis/distributions.hpp"
#include "analysis/models/formula.hpp"
#include "analysis/models/model_frame.hpp"
#include "analysis/models/ordinal.hpp"
#include "analysis/report.hpp"
#include "common/result.hpp"

namespace heritage::analysis::models {

struct OrdinalLrTest {
  std::string term;             // R's label: "mode", "mode:material"
  std::string model;            // m1 (with the term), lme4 syntax
  std::string reduced;          // m0 (without it)
  double loglik = 0.0;          // of m1
  double loglik_reduced = 0.0;  // of m0
  double chisq = 0.0;           // 2 (loglik - loglik_reduced); <= 0 gives p = 1, as pchisq
  int df = 0;                   // coefficients of the term in m1's design
  PValue p;
  std::vector<std::string> warnings;  // of either fit, naming it
};

// Bad input (naming the term) for a term the formula does not have; the
// fits' own errors (a category without observations, ...) as they return them.
common::Result<OrdinalLrTest> ordinal_lr_test(const Formula& formula, const DataFrame& data, const std::string& term,
                                              Link link, const OrdinalControl& control = {});

// One test per fixed term of the formula, in its order (an analysis of
// deviance table); a model two tests share is fitted once.
common::Result<std::vector<OrdinalLrTest>> ordinal_lr_tests(const Formula& formula, const DataFrame& data, Link link,
                                                            const OrdinalControl& control = {});

// The R code of one test on the data frame `d`: m0 and m1 fitted with
// clm or clmm, `lr <- anova(m0, m1)` printed; `extra` is appended to each
// fit's arguments (a control list, say).
std::string ordinal_lr_r_call(const Formula& formula, const OrdinalLrTest& test, Link link,
                              const std::string& extra = "");

// {"effect", "model", "reduced", "loglik", "loglik_reduced", "chisq", "df", "p", "warnings"}
// (p as analysis::to_json writes a PValue; "p_underflow" when it underflows).
nlohmann::json to_json(const OrdinalLrTest& test);
// The table of tests ("Likelihood-ratio tests (Type II) ..."); nothing for csv and json.
void write_ordinal_lr_tests(std::ostream& os, const std::vector<OrdinalLrTest>& tests, Format format);

}  // namespace heritage::analysis::models
