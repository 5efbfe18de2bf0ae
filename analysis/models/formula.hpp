// A model formula in R's / lme4's syntax, parsed into terms the way R's
// terms() expands them: `y ~ a*b + c + (1|g)`, `(x|g)`, `(x||g)`, `a:b`,
// `a/b`, `(a+b)^2`, `0 +` / `- 1`, crossed `(1|g1) + (1|g2)` and nested
// `(1|g1/g2)` or `(1|g1:g2)` grouping. The response may be `log(y)`.
//
// Fixed terms are ordered as R orders them (by degree, then by first
// appearance); the variables of an interaction are ordered by their first
// appearance in the fixed part, so labels are R's (`x:a`, not `a:x`, for
// `y ~ x*a`). `(x||g)` expands as lme4's expandDoubleVerts does:
// `(1|g) + (0 + x|g)`. `(1|g1/g2)` expands to `(1|g1) + (1|g1:g2)`.
// Pure text processing: it knows nothing of data (see model_frame.hpp).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "common/result.hpp"

namespace heritage::analysis::models {

// One term: the variables whose interaction it is (one for a main effect).
// An empty list is the intercept, which is never stored as a term.
struct Term {
  std::vector<std::string> variables;
  std::string label() const;  // "a", "a:b"
  friend bool operator==(const Term&, const Term&) = default;
};

// The right-hand side of a formula without bars: intercept and terms.
struct TermList {
  bool intercept = true;
  std::vector<Term> terms;  // R's order
  std::string text() const;  // "1 + a + b + a:b", "0 + x"
};

// One random-effects term `(effects | group)`.
struct RandomTerm {
  TermList effects;                  // the left of the bar
  std::vector<std::string> group;    // g, or g1, g2 for g1:g2
  std::string group_label() const;   // "g1:g2"
  std::string text() const;          // "(1 + x | g)"
};

struct Formula {
  std::string text;                  // as given
  std::string response;              // the response column
  std::string response_transform;    // "" or "log" (for `log(y) ~ ...`)
  TermList fixed;
  std::vector<RandomTerm> random;    // after expanding || and /
  std::string fixed_text() const;    // "y ~ a + b" (the response, as written, and the fixed part)
  std::string lme4_text() const;     // the whole formula as lme4 reads it
  std::vector<std::string> variables() const;  // every column the formula names, response first, no repeats
};

// Bad input (file "--formula"): a one-line reason naming the offending token
// and its column, such as "unexpected ')' at column 12".
common::Result<Formula> parse_formula(std::string_view text);

}  // namespace heritage::analysis::models
