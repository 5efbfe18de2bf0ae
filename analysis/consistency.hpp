// The summary-statistics consistency check: given reported mean +- SD and n
// per group (the layout of protocols/reported/paper-replication.json, or an explicit
// "groups" array), recompute the t or F test and its p, over the whole range
// the reported rounding allows, and flag every reported p that the summaries
// cannot produce. The seed's ceramics TCT row (reported p = 0.12; its own
// numbers imply p ~ 0.001) is the motivating case.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/result.hpp"

namespace heritage::analysis {

struct SummaryGroup {
  std::string name;
  double mean = 0.0;
  double sd = 0.0;
  double n = 0.0;
  int mean_decimals = 0;  // decimals of the reported mean (its rounding)
  int sd_decimals = 0;
};

struct ReportedP {
  enum class Kind { equal, below, above, not_significant };
  Kind kind = Kind::equal;
  double value = 0.0;  // the p (equal), the bound (below/above) or alpha (not_significant)
  int decimals = 0;    // for `equal`: the rounding of the reported value
};

struct SummaryCheck {
  std::string where;               // JSON pointer of the comparison, e.g. /tct_s/ceramics
  std::vector<SummaryGroup> groups;
  std::string test;                // "Welch t" (2 groups) or "F" (more)
  double statistic = 0.0;          // t (group 1 - group 2) or F
  double df1 = 0.0, df2 = 0.0;
  double p = 1.0;                  // at the reported values
  double p_min = 1.0, p_max = 1.0; // over the rounding box (Welch and Student t)
  std::vector<ReportedP> reported; // every claim made about p ("reported_p", "reported": "n.s.", ...)
  bool consistent = true;          // false: no summaries within rounding give some reported claim
  std::string verdict;             // one line
};

// Walks the document. Bad input names the file and JSON pointer (a group
// without n, a non-positive SD or n).
common::Result<std::vector<SummaryCheck>> check_summaries(const nlohmann::json& doc, const std::string& file);

}  // namespace heritage::analysis
