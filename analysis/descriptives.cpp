#include "analysis/descriptives.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "analysis/linear_model.hpp"

namespace heritage::analysis {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double mean_of(const std::vector<double>& v) {
  CompensatedSum s;
  for (double x : v) s.add(x - v[0]);
  return v[0] + s.value() / static_cast<double>(v.size());
}

double sd_of(const std::vector<double>& v, double mean) {
  CompensatedSum s;
  for (double x : v) s.add((x - mean) * (x - mean));
  return std::sqrt(s.value() / static_cast<double>(v.size() - 1));
}

double median_of(std::vector<double> v) {
  const size_t n = v.size();
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n / 2), v.end());
  const double hi = v[n / 2];
  if (n % 2 == 1) return hi;
  const double lo = *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n / 2));
  return lo + (hi - lo) / 2.0;
}

}  // namespace

CellData cell_data(const Dataset& data) {
  std::vector<const Factor*> factors;
  for (const auto& f : data.between) factors.push_back(&f);
  for (const auto& f : data.within) factors.push_back(&f);
  CellData out;
  size_t n_cells = 1;
  for (const auto* f : factors) {
    out.factors.push_back(f->name);
    n_cells *= f->levels.size();
  }
  auto cell_of_row = [&](size_t r) {
    size_t c = 0;
    for (const auto* f : factors) c = c * f->levels.size() + f->codes[r];
    return c;
  };
  std::vector<std::vector<double>> values(n_cells);
  // As many subjects as rows: one row each, so the rows are the subject means.
  if (data.subject && data.subject->size() != data.rows()) {
    // Per-subject means within each cell. Between factors are constant per
    // subject (the ANOVA checks it), so a subject's cell is fixed by its
    // within cell: dense arrays over subject x within cell, no hashing.
    size_t nw = 1;
    for (const auto& f : data.within) nw *= f.levels.size();
    auto within_cell = [&](size_t r) {
      size_t c = 0;
      for (const auto& f : data.within) c = c * f.levels.size() + f.codes[r];
      return c;
    };
    const size_t slots = data.subject->size() * nw;
    std::vector<double> first(slots, 0.0), sum(slots, 0.0);
    std::vector<std::uint32_t> count(slots, 0);
    std::vector<size_t> cell(slots, 0);
    std::vector<size_t> order;  // slots in order of first appearance
    for (size_t r = 0; r < data.rows(); ++r) {
      const size_t k = data.subject->codes[r] * nw + within_cell(r);
      if (count[k] == 0) {
        first[k] = data.dv[r];
        cell[k] = cell_of_row(r);
        order.push_back(k);
      }
      sum[k] += data.dv[r] - first[k];
      ++count[k];
    }
    for (size_t k : order)
      values[cell[k]].push_back(data.dv_offset + (first[k] + sum[k] / static_cast<double>(count[k])));
  } else {
    for (size_t r = 0; r < data.rows(); ++r) values[cell_of_row(r)].push_back(data.dv_offset + data.dv[r]);
  }
  for (size_t c = 0; c < n_cells; ++c) {
    if (values[c].empty()) continue;
    std::vector<std::string> levels(factors.size());
    size_t rest = c;
    for (size_t k = factors.size(); k-- > 0;) {
      levels[k] = factors[k]->levels[rest % factors[k]->levels.size()];
      rest /= factors[k]->levels.size();
    }
    out.levels.push_back(std::move(levels));
    out.values.push_back(std::move(values[c]));
  }
  return out;
}

CellSummary summarize(std::vector<double> values) {
  CellSummary s;
  s.n = values.size();
  if (s.n == 0) return s;
  s.mean = mean_of(values);
  if (s.n >= 2) {
    s.sd = sd_of(values, s.mean);
    s.se = s.sd / std::sqrt(static_cast<double>(s.n));
    const double q = t_quantile_upper(0.025, static_cast<double>(s.n - 1));
    s.ci_low = s.mean - q * s.se;
    s.ci_high = s.mean + q * s.se;
  } else {
    s.sd = s.se = s.ci_low = s.ci_high = kNaN;
  }
  s.median = median_of(std::move(values));
  return s;
}

Descriptives describe(const CellData& cells) {
  Descriptives d;
  d.factors = cells.factors;
  for (size_t c = 0; c < cells.values.size(); ++c) {
    CellSummary s = summarize(cells.values[c]);
    s.levels = cells.levels[c];
    d.cells.push_back(std::move(s));
  }
  return d;
}

HedgesG hedges_g(double n1, double mean1, double sd1, double n2, double mean2, double sd2) {
  const double df = n1 + n2 - 2.0;
  const double sp = std::sqrt(((n1 - 1.0) * sd1 * sd1 + (n2 - 1.0) * sd2 * sd2) / df);
  const double d = (mean1 - mean2) / sp;
  const double j = 1.0 - 3.0 / (4.0 * (n1 + n2) - 9.0);  // small-sample correction
  HedgesG h;
  h.g = j * d;
  const double se = std::sqrt((n1 + n2) / (n1 * n2) + h.g * h.g / (2.0 * (n1 + n2)));
  const double z = normal_quantile_upper(0.025);
  h.ci_low = h.g - z * se;
  h.ci_high = h.g + z * se;
  return h;
}

TTest welch_t_test(double n1, double mean1, double sd1, double n2, double mean2, double sd2) {
  TTest t;
  t.mean_difference = mean1 - mean2;
  const double v1 = sd1 * sd1 / n1, v2 = sd2 * sd2 / n2;
  const double se = std::sqrt(v1 + v2);
  t.df = (v1 + v2) * (v1 + v2) / (v1 * v1 / (n1 - 1.0) + v2 * v2 / (n2 - 1.0));
  if (se > 0.0) t.t = t.mean_difference / se;
  else t.t = t.mean_difference == 0.0 ? kNaN : std::copysign(HUGE_VAL, t.mean_difference);
  if (!(t.df > 0.0)) t.df = n1 + n2 - 2.0;
  t.p = t_two_sided(t.t, t.df);
  t.effect = hedges_g(n1, mean1, sd1, n2, mean2, sd2);
  return t;
}

TTest student_t_test(double n1, double mean1, double sd1, double n2, double mean2, double sd2) {
  TTest t;
  t.mean_difference = mean1 - mean2;
  t.df = n1 + n2 - 2.0;
  const double sp2 = ((n1 - 1.0) * sd1 * sd1 + (n2 - 1.0) * sd2 * sd2) / t.df;
  const double se = std::sqrt(sp2 * (1.0 / n1 + 1.0 / n2));
  if (se > 0.0) t.t = t.mean_difference / se;
  else t.t = t.mean_difference == 0.0 ? kNaN : std::copysign(HUGE_VAL, t.mean_difference);
  t.p = t_two_sided(t.t, t.df);
  t.effect = hedges_g(n1, mean1, sd1, n2, mean2, sd2);
  return t;
}

std::vector<double> holm(std::span<const double> p) {
  const size_t m = p.size();
  std::vector<size_t> order(m);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return p[a] < p[b]; });
  std::vector<double> adj(m);
  double running = 0.0;
  for (size_t i = 0; i < m; ++i) {
    const double v = std::min(1.0, static_cast<double>(m - i) * p[order[i]]);
    running = std::max(running, v);
    adj[order[i]] = running;
  }
  return adj;
}

std::vector<double> bonferroni(std::span<const double> p) {
  std::vector<double> adj;
  for (double v : p) adj.push_back(std::min(1.0, static_cast<double>(p.size()) * v));
  return adj;
}

std::vector<double> benjamini_hochberg(std::span<const double> p) {
  const size_t m = p.size();
  std::vector<size_t> order(m);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return p[a] > p[b]; });  // largest first
  std::vector<double> adj(m);
  double running = 1.0;
  for (size_t i = 0; i < m; ++i) {
    const double rank = static_cast<double>(m - i);  // rank of p[order[i]] in ascending order
    running = std::min(running, static_cast<double>(m) / rank * p[order[i]]);
    adj[order[i]] = running;
  }
  return adj;
}

BrownForsythe brown_forsythe(const std::vector<std::vector<double>>& groups) {
  std::vector<std::vector<double>> z;
  double n = 0.0;
  for (const auto& gv : groups) {
    const double med = median_of(gv);
    std::vector<double> zi;
    for (double x : gv) zi.push_back(std::fabs(x - med));
    n += static_cast<double>(gv.size());
    z.push_back(std::move(zi));
  }
  const double k = static_cast<double>(groups.size());
  CompensatedSum total;
  for (const auto& zi : z)
    for (double v : zi) total.add(v);
  const double grand = total.value() / n;
  CompensatedSum between, within;
  for (const auto& zi : z) {
    const double m = mean_of(zi);
    between.add(static_cast<double>(zi.size()) * (m - grand) * (m - grand));
    for (double v : zi) within.add((v - m) * (v - m));
  }
  BrownForsythe bf;
  bf.df1 = k - 1.0;
  bf.df2 = n - k;
  const double msw = within.value() / bf.df2;
  const double msb = between.value() / bf.df1;
  bf.F = msw > 0.0 ? msb / msw : (msb > 0.0 ? HUGE_VAL : kNaN);
  bf.p = f_upper(bf.F, bf.df1, bf.df2);
  return bf;
}

namespace {

struct TwoByK {
  const Factor* arm = nullptr;
  const Factor* by = nullptr;
  Descriptives d;
};

common::Result<TwoByK> two_by_k(const Dataset& data, const Descriptives* precomputed) {
  TwoByK out;
  if (data.between.empty()) return common::bad_input(data.source, "--between", "simple effects need a between factor");
  out.arm = &data.between[0];
  if (data.within.size() == 1) out.by = &data.within[0];
  else if (data.between.size() == 2) out.by = &data.between[1];
  else return common::bad_input(data.source, "--within", "simple effects need a second factor");
  if (out.arm->levels.size() != 2)
    return common::bad_input(data.source, out.arm->name,
                             "simple effects compare two levels of '" + out.arm->name + "', it has " +
                                 std::to_string(out.arm->levels.size()));
  if (precomputed) out.d = *precomputed;
  else out.d = describe(cell_data(data));
  // Cells over (first between factor, second factor); with the designs the
  // ANOVA accepts these are exactly the dataset's cells.
  if (out.d.factors.size() != 2)
    return common::bad_input(data.source, out.arm->name, "simple effects need exactly two factors");
  return out;
}

const CellSummary* find_cell(const Descriptives& d, const std::string& a, const std::string& b) {
  for (const auto& c : d.cells)
    if (c.levels[0] == a && c.levels[1] == b) return &c;
  return nullptr;
}

}  // namespace

common::Result<std::vector<SimpleEffect>> simple_effects(const Dataset& data, const Descriptives* cells) {
  auto tk = two_by_k(data, cells);
  if (!tk) return tk.error();
  std::vector<SimpleEffect> out;
  for (const auto& level : tk->by->levels) {
    const CellSummary* c1 = find_cell(tk->d, tk->arm->levels[0], level);
    const CellSummary* c2 = find_cell(tk->d, tk->arm->levels[1], level);
    if (!c1 || !c2 || c1->n < 2 || c2->n < 2) continue;
    SimpleEffect e;
    e.factor = tk->arm->name;
    e.level_1 = tk->arm->levels[0];
    e.level_2 = tk->arm->levels[1];
    e.within_factor = tk->by->name;
    e.within_level = level;
    const double n1 = static_cast<double>(c1->n), n2 = static_cast<double>(c2->n);
    e.test = welch_t_test(n1, c1->mean, c1->sd, n2, c2->mean, c2->sd);
    out.push_back(std::move(e));
  }
  std::vector<double> p;
  for (const auto& e : out) p.push_back(e.test.p.kind == PValue::Kind::undefined ? 1.0 : e.test.p.p);
  const auto adj = holm(p);
  for (size_t i = 0; i < out.size(); ++i) out[i].p_holm = adj[i];
  return out;
}

common::Result<std::vector<ArmTaskRow>> arm_task_table(const Dataset& data, const Descriptives* cells) {
  auto tk = two_by_k(data, cells);
  if (!tk) return tk.error();
  std::vector<ArmTaskRow> rows;
  for (const auto& level : tk->by->levels) {
    const CellSummary* c1 = find_cell(tk->d, tk->arm->levels[0], level);
    const CellSummary* c2 = find_cell(tk->d, tk->arm->levels[1], level);
    if (!c1 || !c2) continue;
    ArmTaskRow row;
    row.task = level;
    row.arm_1 = tk->arm->levels[0];
    row.arm_2 = tk->arm->levels[1];
    row.summary_1 = *c1;
    row.summary_2 = *c2;
    row.improvement_percent = c1->mean != 0.0 ? (c1->mean - c2->mean) / c1->mean * 100.0 : kNaN;
    if (c1->n >= 2 && c2->n >= 2)
      row.p = welch_t_test(static_cast<double>(c1->n), c1->mean, c1->sd, static_cast<double>(c2->n), c2->mean, c2->sd).p;
    else
      row.p = PValue{1.0, PValue::Kind::undefined};
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace heritage::analysis
