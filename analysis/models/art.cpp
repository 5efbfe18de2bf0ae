#include "analysis/models/art.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>

#include "analysis/models/factorial_lm.hpp"
#include "analysis/models/studentized_range.hpp"

namespace heritage::analysis::models {

namespace {

// ARTool's tolerance (all.equal's default): sqrt(machine epsilon).
const double kFuzzy = std::sqrt(std::numeric_limits<double>::epsilon());

bool is_missing(std::string_view cell) { return cell.empty() || cell == "NA"; }

// Row means of y over the cells of the factors in `subset`.
std::vector<double> cell_means(const std::vector<double>& y, const std::vector<Factor>& factors,
                               std::uint32_t subset) {
  const size_t n = y.size();
  std::vector<size_t> cell(n, 0);
  size_t radix = 1;
  for (size_t f = 0; f < factors.size(); ++f) {
    if (!(subset & (1u << f))) continue;
    for (size_t i = 0; i < n; ++i) cell[i] += radix * factors[f].codes[i];
    radix *= factors[f].levels.size();
  }
  std::map<size_t, std::pair<double, double>> acc;  // cell -> (sum, count)
  for (size_t i = 0; i < n; ++i) {
    auto& a = acc[cell[i]];
    a.first += y[i];
    a.second += 1.0;
  }
  std::vector<double> out(n);
  for (size_t i = 0; i < n; ++i) {
    const auto& a = acc[cell[i]];
    out[i] = a.first / a.second;
  }
  return out;
}

// The aligned response for one term: residual from the full cell means plus
// the term's estimated effect (inclusion-exclusion over its sub-terms).
Eigen::VectorXd align_one(const std::vector<double>& y, const std::vector<Factor>& factors, std::uint32_t term,
                          std::map<std::uint32_t, std::vector<double>>& means) {
  auto mean_of = [&](std::uint32_t s) -> const std::vector<double>& {
    auto it = means.find(s);
    if (it == means.end()) it = means.emplace(s, cell_means(y, factors, s)).first;
    return it->second;
  };
  const std::uint32_t full = (1u << factors.size()) - 1u;
  const auto& full_mean = mean_of(full);
  const size_t n = y.size();
  Eigen::VectorXd a(static_cast<Eigen::Index>(n));
  for (size_t i = 0; i < n; ++i) a[static_cast<Eigen::Index>(i)] = y[i] - full_mean[i];
  // Every subset of term, the empty set (grand mean) included.
  std::uint32_t s = term;
  while (true) {
    const double sign = ((std::popcount(term) - std::popcount(s)) % 2) ? -1.0 : 1.0;
    const auto& m = mean_of(s);
    for (size_t i = 0; i < n; ++i) a[static_cast<Eigen::Index>(i)] += sign * m[i];
    if (s == 0) break;
    s = (s - 1) & term;
  }
  return a;
}

int factor_index(const std::vector<Factor>& factors, const std::string& name) {
  for (size_t f = 0; f < factors.size(); ++f)
    if (factors[f].name == name) return static_cast<int>(f);
  return -1;
}

// Uses aov with Error(subject) when some subject has more than one row.
bool needs_strata(const ArtData& d) {
  if (!d.subject) return false;
  std::vector<int> seen(d.subject->size(), 0);
  for (auto s : d.subject->codes)
    if (++seen[s] > 1) return true;
  return false;
}

}  // namespace

Eigen::MatrixXd art_align(const std::vector<double>& y, const std::vector<Factor>& factors,
                          const std::vector<std::uint32_t>& terms) {
  std::map<std::uint32_t, std::vector<double>> means;
  Eigen::MatrixXd out(static_cast<Eigen::Index>(y.size()), static_cast<Eigen::Index>(terms.size()));
  for (size_t t = 0; t < terms.size(); ++t) out.col(static_cast<Eigen::Index>(t)) = align_one(y, factors, terms[t], means);
  return out;
}

Eigen::VectorXd art_rank(const Eigen::VectorXd& x) {
  const Eigen::Index n = x.size();
  std::vector<double> key(static_cast<size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) key[static_cast<size_t>(i)] = std::round(x[i] * 1e8);
  std::vector<Eigen::Index> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  std::sort(order.begin(), order.end(),
            [&](Eigen::Index a, Eigen::Index b) { return key[static_cast<size_t>(a)] < key[static_cast<size_t>(b)]; });
  Eigen::VectorXd r(n);
  for (Eigen::Index i = 0; i < n;) {
    Eigen::Index j = i;
    while (j + 1 < n && key[static_cast<size_t>(order[static_cast<size_t>(j + 1)])] ==
                            key[static_cast<size_t>(order[static_cast<size_t>(i)])])
      ++j;
    const double mean_rank = 0.5 * static_cast<double>(i + j) + 1.0;
    for (Eigen::Index k = i; k <= j; ++k) r[order[static_cast<size_t>(k)]] = mean_rank;
    i = j + 1;
  }
  return r;
}

common::Result<ArtData> art_data_from_csv(const CsvTable& table, const ArtSpec& spec) {
  ArtData d;
  d.source = table.file();
  d.dv = spec.dv;
  auto column = [&](const std::string& name, const std::string& flag) -> common::Result<size_t> {
    if (auto c = table.column(name)) return *c;
    return common::bad_input(table.file(), flag, "no column '" + name + "' in the header");
  };
  auto dv_col = column(spec.dv, "--dv");
  if (!dv_col) return dv_col.error();
  if (spec.between.empty() && spec.within.empty())
    return common::bad_input(table.file(), "--between", "name a between factor (--between) or a within factor (--within)");
  if (!spec.within.empty() && !spec.subject)
    return common::bad_input(table.file(), "--subject", "a within factor needs the subject column");
  std::vector<std::pair<std::string, size_t>> factor_cols;
  std::vector<std::string> names;
  for (const auto& b : spec.between) {
    auto c = column(b, "--between");
    if (!c) return c.error();
    factor_cols.emplace_back(b, *c);
    d.within.push_back(false);
  }
  for (const auto& w : spec.within) {
    auto c = column(w, "--within");
    if (!c) return c.error();
    factor_cols.emplace_back(w, *c);
    d.within.push_back(true);
  }
  for (size_t a = 0; a < factor_cols.size(); ++a)
    for (size_t b = 0; b < a; ++b)
      if (factor_cols[a].first == factor_cols[b].first)
        return common::bad_input(table.file(), factor_cols[a].first, "factor named twice");
  std::optional<size_t> subject_col;
  if (spec.subject) {
    auto c = column(*spec.subject, "--subject");
    if (!c) return c.error();
    subject_col = *c;
  }
  const size_t n = table.rows();
  std::vector<std::vector<std::string>> values(factor_cols.size());
  std::vector<std::string> subjects;
  for (size_t i = 0; i < n; ++i) {
    const auto cell = trim_cell(table.cell(i, *dv_col));
    const std::string where = table.file() + ":" + std::to_string(table.line(i));
    if (is_missing(cell))
      return common::bad_input(where, spec.dv, "missing response (ART needs complete data, as ARTool)");
    double v = 0.0;
    const auto res = std::from_chars(cell.data(), cell.data() + cell.size(), v);
    if (res.ec != std::errc() || res.ptr != cell.data() + cell.size() || !std::isfinite(v))
      return common::bad_input(where, spec.dv, "'" + std::string(cell) + "' is not a number");
    d.y.push_back(v);
    for (size_t f = 0; f < factor_cols.size(); ++f) {
      const auto fc = trim_cell(table.cell(i, factor_cols[f].second));
      if (is_missing(fc)) return common::bad_input(where, factor_cols[f].first, "missing factor level");
      values[f].emplace_back(fc);
    }
    if (subject_col) {
      const auto sc = trim_cell(table.cell(i, *subject_col));
      if (is_missing(sc)) return common::bad_input(where, *spec.subject, "missing subject");
      subjects.emplace_back(sc);
    }
  }
  if (n == 0) return common::bad_input(table.file(), spec.dv, "no rows");
  for (size_t f = 0; f < factor_cols.size(); ++f) {
    d.factors.push_back(make_factor(factor_cols[f].first, values[f]));
    if (d.factors.back().levels.size() < 2)
      return common::bad_input(table.file(), factor_cols[f].first, "a factor needs at least two levels");
  }
  if (subject_col) {
    d.subject = make_subject_ids(*spec.subject, subjects);
    // A between factor must be constant within each subject.
    for (size_t f = 0; f < d.factors.size(); ++f) {
      if (d.within[f]) continue;
      std::vector<std::int64_t> level(d.subject->size(), -1);
      for (size_t i = 0; i < n; ++i) {
        auto& l = level[d.subject->codes[i]];
        const auto code = static_cast<std::int64_t>(d.factors[f].codes[i]);
        if (l >= 0 && l != code)
          return common::bad_input(table.file() + ":" + std::to_string(table.line(i)), d.factors[f].name,
                                   "subject '" + std::string(d.subject->id(d.subject->codes[i])) +
                                       "' has more than one level of a between factor");
        l = code;
      }
    }
  }
  return d;
}

common::Result<ArtResult> art_anova(const ArtData& data) {
  const bool strata = needs_strata(data);
  std::optional<SubjectIds> subject;
  if (strata) subject = data.subject;
  auto model = FactorialModel::make(data.source, data.factors, subject);
  if (!model) return model.error();
  ArtResult r;
  r.model = strata ? "aov" : "lm";
  r.dv = data.dv;
  if (data.subject) r.subject = data.subject->name;
  r.n_observations = data.y.size();
  const auto& terms = model->terms();
  for (auto t : terms) r.effects.push_back(term_name(t, data.factors));
  r.aligned = art_align(data.y, data.factors, terms);
  r.ranks.resize(r.aligned.rows(), r.aligned.cols());
  for (Eigen::Index j = 0; j < r.aligned.cols(); ++j) r.ranks.col(j) = art_rank(r.aligned.col(j));

  double sum_abs_F = 0.0;
  size_t count_F = 0;
  double sum_abs_sums = 0.0;
  for (size_t j = 0; j < terms.size(); ++j) {
    const auto jj = static_cast<Eigen::Index>(j);
    const double s = r.aligned.col(jj).sum();
    r.aligned_sums.push_back(s);
    sum_abs_sums += std::abs(s);
    auto to_row = [&](const TermTest& tt) {
      ArtTest a;
      a.effect = term_name(tt.term, data.factors);
      a.aligned_by = r.effects[j];
      a.error = tt.stratum;
      a.df1 = tt.df1;
      a.df2 = tt.df2;
      a.ss = tt.ss;
      a.ss_error = tt.ss_error;
      a.F = tt.F;
      a.p = std::isnan(tt.F) ? PValue{1.0, PValue::Kind::undefined} : f_upper(tt.F, tt.df1, tt.df2);
      return a;
    };
    for (const auto& tt : model->test(r.ranks.col(jj)))
      if (tt.term == terms[j]) r.anova.push_back(to_row(tt));
    for (const auto& tt : model->test(r.aligned.col(jj))) {
      if (tt.term == terms[j]) continue;
      r.aligned_anova.push_back(to_row(tt));
      if (std::isnan(tt.F)) continue;
      r.max_aligned_F = std::max(r.max_aligned_F, std::abs(tt.F));
      sum_abs_F += std::abs(tt.F);
      ++count_F;
    }
  }
  r.aligned_sums_zero = sum_abs_sums / static_cast<double>(terms.size()) <= kFuzzy;
  r.aligned_F_zero = count_F == 0 || sum_abs_F / static_cast<double>(count_F) <= kFuzzy;
  if (!r.aligned_sums_zero) r.warnings.push_back("aligned responses do not sum to ~0: ART may not be appropriate");
  if (!r.aligned_F_zero)
    r.warnings.push_back(
        "F values of ANOVAs on aligned responses not of interest are not all ~0: ART may not be appropriate");
  for (const auto& row : r.anova)
    if (std::isnan(row.F))
      r.warnings.push_back("effect " + row.effect + " in stratum " + row.error + " has no residual df: no F test");
  return r;
}

common::Result<ArtContrasts> art_contrasts(const ArtData& data, const std::string& term) {
  const bool strata = needs_strata(data);
  // The term's factors, in the order written.
  std::vector<int> in_term;
  size_t start = 0;
  while (start <= term.size()) {
    const size_t colon = term.find(':', start);
    const std::string name = term.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
    const int f = factor_index(data.factors, name);
    if (f < 0) return common::bad_input(data.source, "--contrasts", "'" + name + "' is not a factor of the model");
    if (std::find(in_term.begin(), in_term.end(), f) != in_term.end())
      return common::bad_input(data.source, "--contrasts", "'" + name + "' appears twice in the term");
    in_term.push_back(f);
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  const size_t n = data.y.size();
  // The combined factor (levels "a,b", sorted) and the remaining factors.
  std::vector<std::string> labels(n);
  for (size_t i = 0; i < n; ++i)
    for (size_t k = 0; k < in_term.size(); ++k) {
      const Factor& f = data.factors[static_cast<size_t>(in_term[k])];
      if (k) labels[i] += ',';
      labels[i] += f.levels[f.codes[i]];
    }
  std::vector<Factor> factors;
  for (size_t f = 0; f < data.factors.size(); ++f)
    if (std::find(in_term.begin(), in_term.end(), static_cast<int>(f)) == in_term.end())
      factors.push_back(data.factors[f]);
  factors.push_back(make_factor(term, labels));
  const std::uint32_t combined = 1u << (factors.size() - 1);
  std::map<std::uint32_t, std::vector<double>> means;
  const Eigen::VectorXd ranks = art_rank(align_one(data.y, factors, combined, means));

  // The saturated model's cell means of the ranks; every cell must be filled.
  const Factor& C = factors.back();
  const size_t k = C.levels.size();
  size_t others = 1;
  for (size_t f = 0; f + 1 < factors.size(); ++f) others *= factors[f].levels.size();
  auto cell_of = [&](size_t i) {  // (other factors' cell) * k + combined level
    size_t o = 0, radix = 1;
    for (size_t f = 0; f + 1 < factors.size(); ++f) {
      o += radix * factors[f].codes[i];
      radix *= factors[f].levels.size();
    }
    return o * k + C.codes[i];
  };
  std::vector<double> sum(others * k, 0.0), count(others * k, 0.0);
  for (size_t i = 0; i < n; ++i) {
    const size_t cell = cell_of(i);
    sum[cell] += ranks[static_cast<Eigen::Index>(i)];
    count[cell] += 1.0;
  }
  double rss = 0.0;
  for (size_t c = 0; c < sum.size(); ++c) {
    if (count[c] == 0.0)
      return common::bad_input(data.source, "--contrasts", "an empty cell: the contrasts are not estimable");
    sum[c] /= count[c];
  }
  for (size_t i = 0; i < n; ++i) {
    const double e = ranks[static_cast<Eigen::Index>(i)] - sum[cell_of(i)];
    rss += e * e;
  }
  double df = static_cast<double>(n) - static_cast<double>(sum.size());
  double sigma2 = df > 0 ? rss / df : 0.0;
  if (strata) {
    // aov with Error(subject): a term whose factors are all between (or all
    // within) subjects is estimated in one stratum, whose residual mean
    // square and df the contrasts use, when the design is balanced.
    bool all_between = true, all_within = true;
    for (int f : in_term) (data.within[static_cast<size_t>(f)] ? all_between : all_within) = false;
    for (size_t c = 1; c < count.size(); ++c)
      if (count[c] != count[0]) all_between = all_within = false;
    if (!all_between && !all_within)
      return common::bad_input(data.source, "--contrasts",
                               "ART-C with Error(subject) is implemented for balanced designs and terms whose factors "
                               "are all between or all within subjects");
    auto model = FactorialModel::make(data.source, factors, data.subject);
    if (!model) return model.error();
    bool found = false;
    for (const auto& tt : model->test(ranks)) {
      if (tt.term != combined) continue;
      if (found || tt.df2 <= 0)
        return common::bad_input(data.source, "--contrasts", "the term is not estimated in one error stratum");
      found = true;
      df = tt.df2;
      sigma2 = tt.ss_error / tt.df2;
    }
    if (!found) return common::bad_input(data.source, "--contrasts", "the term is not estimable");
  }
  if (df <= 0) return common::bad_input(data.source, "--contrasts", "no residual degrees of freedom");
  std::vector<double> emm(k, 0.0), inv_n(k, 0.0);
  for (size_t o = 0; o < others; ++o)
    for (size_t c = 0; c < k; ++c) {
      emm[c] += sum[o * k + c] / static_cast<double>(others);
      inv_n[c] += 1.0 / count[o * k + c];
    }
  ArtContrasts out;
  out.term = term;
  out.n_means = k;
  const double m2 = static_cast<double>(others) * static_cast<double>(others);
  for (size_t a = 0; a < k; ++a)
    for (size_t b = a + 1; b < k; ++b) {
      ArtContrast row;
      row.contrast = C.levels[a] + " - " + C.levels[b];
      row.estimate = emm[a] - emm[b];
      row.se = std::sqrt(sigma2 * (inv_n[a] + inv_n[b]) / m2);
      row.df = df;
      row.t = row.estimate / row.se;
      row.p = studentized_range_upper(std::abs(row.t) * std::sqrt(2.0), static_cast<double>(k), df);
      out.rows.push_back(row);
    }
  return out;
}

}  // namespace heritage::analysis::models
