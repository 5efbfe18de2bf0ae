#include "analysis/anova.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <span>
#include <string>

#include "analysis/bulk_memory.hpp"
#include "analysis/linear_model.hpp"
#include "analysis/sphericity.hpp"

namespace heritage::analysis {

namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A term: indices into a factor list, ascending.
using Term = std::vector<size_t>;

// The terms of f1 * f2 * ... * fn as R orders them: by order, then
// lexicographically (a, b, c, a:b, a:c, b:c, a:b:c).
std::vector<Term> crossed_terms(size_t n) {
  std::vector<Term> out;
  for (size_t k = 1; k <= n; ++k) {
    Term t(k);
    std::iota(t.begin(), t.end(), size_t{0});
    while (true) {
      out.push_back(t);
      size_t i = k;
      while (i > 0 && t[i - 1] == n - k + i - 1) --i;
      if (i == 0) break;
      ++t[i - 1];
      for (size_t j = i; j < k; ++j) t[j] = t[j - 1] + 1;
    }
  }
  return out;
}

Term every_factor(size_t n) {
  Term t(n);
  std::iota(t.begin(), t.end(), size_t{0});
  return t;
}

bool contains(const Term& big, const Term& small) {
  return std::includes(big.begin(), big.end(), small.begin(), small.end());
}

std::string join_names(const std::vector<const Factor*>& factors, const Term& t, const std::string& sep = ":") {
  std::string s;
  for (size_t i : t) s += (s.empty() ? "" : sep) + factors[i]->name;
  return s;
}

// Mixed-radix index of a combination of levels, the first factor slowest.
struct Grid {
  std::vector<const Factor*> factors;
  std::vector<size_t> stride;
  size_t cells = 1;

  explicit Grid(std::vector<const Factor*> f) : factors(std::move(f)), stride(factors.size()) {
    for (size_t i = factors.size(); i-- > 0;) {
      stride[i] = cells;
      cells *= factors[i]->levels.size();
    }
  }
  std::uint32_t cell_of_row(size_t r) const {
    size_t c = 0;
    for (size_t i = 0; i < factors.size(); ++i) c += factors[i]->codes[r] * stride[i];
    return static_cast<std::uint32_t>(c);
  }
  size_t level(size_t cell, size_t i) const { return cell / stride[i] % factors[i]->levels.size(); }
  std::string label(size_t cell) const {
    std::string s;
    for (size_t i = 0; i < factors.size(); ++i)
      s += (i ? ", " : "") + factors[i]->name + "=" + factors[i]->levels[level(cell, i)];
    return s;
  }
};

// Orthonormal basis of R^L: row 0 the constant 1/sqrt(L), rows 1..L-1 the
// normalised Helmert contrasts.
std::vector<std::vector<double>> orthonormal_basis(size_t L) {
  std::vector<std::vector<double>> H(L, std::vector<double>(L, 0.0));
  for (size_t j = 0; j < L; ++j) H[0][j] = 1.0 / std::sqrt(static_cast<double>(L));
  for (size_t k = 1; k < L; ++k) {
    const double norm = std::sqrt(static_cast<double>(k * (k + 1)));
    for (size_t j = 0; j < k; ++j) H[k][j] = 1.0 / norm;
    H[k][k] = -static_cast<double>(k) / norm;
  }
  return H;
}

// Sum-to-zero (contr.sum) columns of a factor over the cells.
DesignColumns sum_columns(const std::vector<std::uint32_t>& level_of_cell, size_t levels) {
  DesignColumns cols(levels - 1, std::vector<double>(level_of_cell.size(), 0.0));
  for (size_t c = 0; c < level_of_cell.size(); ++c) {
    const std::uint32_t l = level_of_cell[c];
    for (size_t k = 0; k + 1 < levels; ++k) cols[k][c] = l == k ? 1.0 : (l == levels - 1 ? -1.0 : 0.0);
  }
  return cols;
}

DesignColumns product(const DesignColumns& a, const DesignColumns& b) {
  DesignColumns out;
  for (const auto& x : a)
    for (const auto& y : b) {
      std::vector<double> col(x.size());
      for (size_t c = 0; c < x.size(); ++c) col[c] = x[c] * y[c];
      out.push_back(std::move(col));
    }
  return out;
}

double safe_ratio(double num, double den) {
  if (den > 0.0) return num / den;
  return num > 0.0 ? std::numeric_limits<double>::infinity() : kNaN;
}

double share(double part, double whole) { return whole > 0.0 ? part / whole : kNaN; }

// Each analysed unit (a subject, or a row when there is no subject column)
// with its between cell and its mean in every within cell.
struct Units {
  std::vector<std::uint32_t> between_cell;  // per complete unit
  std::vector<double> values;               // per complete unit: within cells, row-major
  std::vector<Exclusion> excluded;
  size_t averaged_slots = 0;
  size_t rows_used = 0;
};

common::Result<Units> collect_units(const Dataset& data, const Grid& between, const Grid& within) {
  const bool by_subject = data.subject.has_value();
  const size_t n_units = by_subject ? data.subject->size() : data.rows();
  const size_t W = within.cells;
  auto unit_name = [&](size_t u) {
    return by_subject ? std::string(data.subject->id(u)) : "row " + std::to_string(data.lines[u]);
  };
  if (W == 1 && n_units == data.rows()) {
    // One row per unit (every row has its own subject code): the rows are the
    // units, and no unit can be in two cells or miss a cell.
    Units out;
    out.values = data.dv;
    reserve_bulk(out.between_cell, n_units);
    for (size_t r = 0; r < data.rows(); ++r) out.between_cell.push_back(between.cell_of_row(r));
    out.rows_used = data.rows();
    return out;
  }
  std::vector<std::uint32_t> cell(n_units, kNone), cell_row(n_units, 0);
  std::vector<double> first, sum;
  std::vector<std::uint32_t> count;
  reserve_bulk(first, n_units * W);
  reserve_bulk(sum, n_units * W);
  reserve_bulk(count, n_units * W);
  first.assign(n_units * W, 0.0);
  sum.assign(n_units * W, 0.0);
  count.assign(n_units * W, 0);
  for (size_t r = 0; r < data.rows(); ++r) {
    const size_t u = by_subject ? data.subject->codes[r] : r;
    const std::uint32_t c = between.cell_of_row(r);
    if (cell[u] == kNone) {
      cell[u] = c;
      cell_row[u] = static_cast<std::uint32_t>(r);
    } else if (cell[u] != c) {
      return common::bad_input(data.source, by_subject ? data.subject->name : data.dv_name,
                               "subject '" + unit_name(u) + "' is in two between-subjects cells (" + between.label(cell[u]) +
                                   " at line " + std::to_string(data.lines[cell_row[u]]) + ", " + between.label(c) +
                                   " at line " + std::to_string(data.lines[r]) + ")");
    }
    const size_t k = u * W + within.cell_of_row(r);
    if (count[k] == 0) first[k] = data.dv[r];
    else sum[k] += data.dv[r] - first[k];
    ++count[k];
  }

  Units out;
  reserve_bulk(out.values, n_units * W);
  reserve_bulk(out.between_cell, n_units);
  const std::string sep = within.factors.size() > 1 ? "; " : ", ";
  for (size_t u = 0; u < n_units; ++u) {
    if (cell[u] == kNone) continue;  // a subject code with no row left
    std::string missing;
    size_t n_missing = 0, used = 0;
    for (size_t w = 0; w < W; ++w) {
      const size_t k = u * W + w;
      used += count[k];
      if (count[k] > 0) continue;
      if (++n_missing <= 6) missing += (missing.empty() ? "" : sep) + within.label(w);
    }
    if (n_missing > 0) {
      if (n_missing > 6) missing += sep + "and " + std::to_string(n_missing - 6) + " more cells";
      out.excluded.push_back(Exclusion{unit_name(u), "no observation for " + missing});
      continue;
    }
    out.rows_used += used;
    out.between_cell.push_back(cell[u]);
    for (size_t w = 0; w < W; ++w) {
      const size_t k = u * W + w;
      if (count[k] > 1) ++out.averaged_slots;
      out.values.push_back(count[k] == 1 ? first[k] : first[k] + sum[k] / static_cast<double>(count[k]));
    }
  }
  return out;
}

// The contrast scores of every unit: the within-cell means transformed by
// the tensor product of each within factor's orthonormal basis, so that the
// scores of within term T are the coefficients whose factor indices are
// nonzero exactly on T. Each unit is first shifted by its first cell (the
// contrasts do not see it); the constant score gets the shift back relative
// to the first unit's, so a large common offset never enters a sum.
std::vector<double> contrast_scores(const Units& units, const Grid& within) {
  const size_t W = within.cells;
  const size_t N = units.between_cell.size();
  std::vector<std::vector<std::vector<double>>> bases;
  for (const auto* f : within.factors) bases.push_back(orthonormal_basis(f->levels.size()));
  std::vector<double> scores;
  reserve_bulk(scores, N * W);
  scores.resize(N * W);
  const double reference = N > 0 ? units.values[0] : 0.0;
  const double sqrt_w = std::sqrt(static_cast<double>(W));
  std::vector<double> fiber_in, fiber_out;
  for (size_t s = 0; s < N; ++s) {
    double* y = &scores[s * W];
    const double* v = &units.values[s * W];
    const double y0 = v[0];
    for (size_t w = 0; w < W; ++w) y[w] = v[w] - y0;
    for (size_t f = 0; f < within.factors.size(); ++f) {
      const size_t L = within.factors[f]->levels.size(), stride = within.stride[f];
      fiber_in.resize(L);
      fiber_out.resize(L);
      for (size_t outer = 0; outer < W; outer += L * stride)
        for (size_t inner = 0; inner < stride; ++inner) {
          for (size_t j = 0; j < L; ++j) fiber_in[j] = y[outer + j * stride + inner];
          for (size_t k = 0; k < L; ++k) {
            CompensatedSum acc;
            for (size_t j = 0; j < L; ++j) acc.add(bases[f][k][j] * fiber_in[j]);
            fiber_out[k] = acc.value();
          }
          for (size_t k = 0; k < L; ++k) y[outer + k * stride + inner] = fiber_out[k];
        }
    }
    y[0] = sqrt_w * ((y0 - reference) + y[0] / sqrt_w);
  }
  return scores;
}

struct WithinTerm {
  Term factors;                 // indices into the within factors; empty: the between-subjects stratum
  std::vector<size_t> columns;  // its score indices
};

std::vector<WithinTerm> within_terms(const Grid& within) {
  std::vector<WithinTerm> terms{WithinTerm{}};
  for (auto& t : crossed_terms(within.factors.size())) terms.push_back(WithinTerm{std::move(t), {}});
  for (size_t w = 0; w < within.cells; ++w) {
    Term nonzero;
    for (size_t f = 0; f < within.factors.size(); ++f)
      if (within.level(w, f) != 0) nonzero.push_back(f);
    for (auto& t : terms)
      if (t.factors == nonzero) t.columns.push_back(w);
  }
  return terms;
}

// The between-subjects model over the present cells: one contrast per term
// (term 0 the intercept), each the part of the term that the SS type tests.
struct BetweenModel {
  std::vector<Term> terms;  // terms[0] is the intercept (empty)
  std::vector<size_t> present;
  std::vector<double> weight;
  std::vector<CellContrast> contrasts;
};

common::Result<BetweenModel> between_model(const Dataset& data, const Grid& between, const std::vector<double>& count,
                                           SsType type, const std::string& unit_word) {
  BetweenModel m;
  m.terms.push_back(Term{});
  for (auto& t : crossed_terms(between.factors.size())) m.terms.push_back(std::move(t));
  for (size_t c = 0; c < between.cells; ++c) {
    if (count[c] > 0) {
      m.present.push_back(c);
      m.weight.push_back(count[c]);
    } else if (type == SsType::type3) {
      return common::bad_input(data.source, between.factors.back()->name,
                               "cell " + between.label(c) + " has no " + unit_word +
                                   "; Type III sums of squares need every cell (use --ss-type 2 or 1)");
    }
  }
  const size_t n = m.present.size();
  std::vector<DesignColumns> columns(m.terms.size());
  columns[0] = DesignColumns{std::vector<double>(n, 1.0)};
  std::vector<DesignColumns> main(between.factors.size());
  for (size_t f = 0; f < between.factors.size(); ++f) {
    std::vector<std::uint32_t> level(n);
    for (size_t k = 0; k < n; ++k) level[k] = static_cast<std::uint32_t>(between.level(m.present[k], f));
    main[f] = sum_columns(level, between.factors[f]->levels.size());
  }
  for (size_t t = 1; t < m.terms.size(); ++t) {
    columns[t] = main[m.terms[t][0]];
    for (size_t i = 1; i < m.terms[t].size(); ++i) columns[t] = product(columns[t], main[m.terms[t][i]]);
  }
  for (size_t b = 0; b < m.terms.size(); ++b) {
    DesignColumns base;
    auto add = [&](size_t t) { base.insert(base.end(), columns[t].begin(), columns[t].end()); };
    for (size_t t = 0; t < m.terms.size(); ++t) {
      if (t == b) continue;
      const bool in_base = type == SsType::type3   ? true
                           : type == SsType::type2 ? b != 0 && !contains(m.terms[t], m.terms[b])
                                                   : t < b;
      if (in_base) add(t);
    }
    m.contrasts.emplace_back(base, columns[b], m.weight);
    if (b > 0 && m.contrasts.back().df() == 0) {
      const std::string name = join_names(between.factors, m.terms[b]);
      return common::bad_input(data.source, name,
                               std::string(m.terms[b].size() > 1 ? "the interaction " : "the effect ") + name +
                                   " cannot be estimated from the cells present");
    }
  }
  return m;
}

// One stratum's data: the scores of each column by cell (means) and the
// residual SSP matrix.
struct StratumFit {
  std::vector<std::vector<double>> cell_means;  // per column: per present cell
  std::vector<std::vector<double>> error_ssp;
};

StratumFit fit_stratum(const std::vector<double>& scores, size_t W, const std::vector<size_t>& columns,
                       const std::vector<std::uint32_t>& cell_index, size_t n_cells) {
  const size_t p = columns.size();
  const size_t N = cell_index.size();
  StratumFit fit;
  fit.cell_means.assign(p, std::vector<double>(n_cells, 0.0));
  std::vector<double> n(n_cells, 0.0);
  for (size_t s = 0; s < N; ++s) n[cell_index[s]] += 1.0;
  // Means shifted by each cell's first value, so constant cells are exact.
  std::vector<size_t> first_unit(n_cells, N);
  for (size_t s = 0; s < N; ++s)
    if (first_unit[cell_index[s]] == N) first_unit[cell_index[s]] = s;
  for (size_t k = 0; k < p; ++k) {
    std::vector<CompensatedSum> sums(n_cells);
    for (size_t s = 0; s < N; ++s) {
      const size_t c = cell_index[s];
      sums[c].add(scores[s * W + columns[k]] - scores[first_unit[c] * W + columns[k]]);
    }
    for (size_t c = 0; c < n_cells; ++c)
      fit.cell_means[k][c] = scores[first_unit[c] * W + columns[k]] + sums[c].value() / n[c];
  }
  std::vector<std::vector<CompensatedSum>> acc(p, std::vector<CompensatedSum>(p));
  std::vector<double> r(p);
  for (size_t s = 0; s < N; ++s) {
    for (size_t k = 0; k < p; ++k) r[k] = scores[s * W + columns[k]] - fit.cell_means[k][cell_index[s]];
    for (size_t k = 0; k < p; ++k)
      for (size_t l = 0; l <= k; ++l) acc[k][l].add(r[k] * r[l]);
  }
  fit.error_ssp.assign(p, std::vector<double>(p, 0.0));
  for (size_t k = 0; k < p; ++k)
    for (size_t l = 0; l <= k; ++l) fit.error_ssp[k][l] = fit.error_ssp[l][k] = acc[k][l].value();
  return fit;
}

}  // namespace

common::Result<AnovaTable> factorial_anova(const Dataset& data, const AnovaOptions& options) {
  if (data.between.empty() && data.within.empty())
    return common::bad_input(data.source, "--between", "name a between factor (--between) or a within factor (--within)");
  if (!data.within.empty() && !data.subject)
    return common::bad_input(data.source, "--subject", "a within-subjects factor needs the subject column");
  std::vector<const Factor*> bf, wf, all;
  for (const auto& f : data.between) bf.push_back(&f);
  for (const auto& f : data.within) wf.push_back(&f);
  all = bf;
  all.insert(all.end(), wf.begin(), wf.end());
  for (const auto* f : all)
    if (f->levels.size() < 2)
      return common::bad_input(data.source, f->name,
                               "factor '" + f->name + "' has only one level ('" +
                                   (f->levels.empty() ? std::string() : f->levels.front()) + "')");
  for (const auto& o : options.observed)
    if (std::none_of(all.begin(), all.end(), [&](const Factor* f) { return f->name == o; }))
      return common::bad_input(data.source, "--observed", "observed factor '" + o + "' is not a factor of the design");

  const bool has_within = !wf.empty();
  const std::string unit_word = has_within ? "complete subjects" : "observations";
  const Grid between(bf), within(wf);
  auto units = collect_units(data, between, within);
  if (!units) return units.error();
  const size_t N = units->between_cell.size();
  const size_t W = within.cells;

  AnovaTable t;
  t.design = !has_within ? "between" : bf.empty() ? "within" : "mixed";
  t.dv = data.dv_name;
  t.ss_type = options.type;
  for (const auto* f : bf) t.between.push_back(f->name);
  for (const auto* f : wf) t.within.push_back(f->name);
  t.observed = options.observed;
  t.excluded = std::move(units->excluded);
  t.n_subjects = N;
  t.n_observations = has_within ? units->rows_used : data.rows();
  const std::string within_cells = join_names(wf, every_factor(wf.size()), " x ");
  if (units->averaged_slots > 0)
    t.notes.push_back(has_within ? "averaged replicate rows in " + std::to_string(units->averaged_slots) + " subject x " +
                                       within_cells + " cells"
                                 : "averaged the rows of " + std::to_string(units->averaged_slots) +
                                       " subjects with more than one observation");
  if (N == 0)
    return common::bad_input(data.source, data.subject ? data.subject->name : data.dv_name,
                             "no subject has an observation in every " + within_cells + " cell");

  // Between cells present after the exclusions.
  std::vector<double> count(between.cells, 0.0);
  for (auto c : units->between_cell) count[c] += 1.0;
  if (has_within)
    for (size_t f = 0; f < bf.size(); ++f)
      for (size_t l = 0; l < bf[f]->levels.size(); ++l) {
        double n = 0.0;
        for (size_t c = 0; c < between.cells; ++c) n += between.level(c, f) == l ? count[c] : 0.0;
        if (n == 0.0)
          return common::bad_input(data.source, bf[f]->name,
                                   "level " + bf[f]->name + "=" + bf[f]->levels[l] + " has no complete subjects" +
                                       (t.excluded.empty() ? "" : " after excluding subjects with a missing cell"));
      }
  auto model = between_model(data, between, count, options.type, unit_word);
  if (!model) return model.error();
  const size_t m = model->present.size();
  const double df_resid = static_cast<double>(N) - static_cast<double>(m);
  if (df_resid < 1.0)
    return common::bad_input(data.source, data.dv_name,
                             "zero residual degrees of freedom: " + std::to_string(N) +
                                 (has_within ? " complete subjects in " + std::to_string(m) + " between cells"
                                             : " observations in " + std::to_string(m) +
                                                   " cells (each cell needs replicates)"));
  if (m < between.cells) {
    std::string note = "the design has " + std::to_string(between.cells - m) + " empty cell(s)";
    for (size_t b = 1; b < model->terms.size(); ++b) {
      size_t full_df = 1;
      for (size_t f : model->terms[b]) full_df *= bf[f]->levels.size() - 1;
      if (model->contrasts[b].df() < full_df)
        note += "; " + join_names(bf, model->terms[b]) + " has " + std::to_string(model->contrasts[b].df()) + " df";
    }
    t.notes.push_back(note);
  }
  std::vector<std::uint32_t> cell_index(between.cells, kNone);
  for (size_t k = 0; k < m; ++k) cell_index[model->present[k]] = static_cast<std::uint32_t>(k);
  std::vector<std::uint32_t> unit_cell(N);
  for (size_t s = 0; s < N; ++s) unit_cell[s] = cell_index[units->between_cell[s]];

  const std::vector<double> scores = contrast_scores(*units, within);
  units->values = {};
  const std::vector<WithinTerm> wterms = within_terms(within);
  const std::string subject_name = data.subject ? data.subject->name : "subject";
  const std::string between_names = join_names(bf, every_factor(bf.size()));

  struct Pending {
    Effect effect;
    std::vector<size_t> factors;  // indices into `all`
  };
  std::vector<Pending> effects;
  double total_error_ss = 0.0;
  for (const auto& wt : wterms) {
    const double p = static_cast<double>(wt.columns.size());
    const StratumFit fit = fit_stratum(scores, W, wt.columns, unit_cell, m);
    CompensatedSum error_trace;
    for (size_t k = 0; k < wt.columns.size(); ++k) error_trace.add(fit.error_ssp[k][k]);
    const double error_ss = error_trace.value();
    const double error_df = df_resid * p;
    total_error_ss += error_ss;
    const std::string wname = join_names(wf, wt.factors);
    const std::string stratum = !has_within ? "residual"
                                            : subject_name + (between_names.empty() ? "" : ":" + between_names) +
                                                  (wname.empty() ? "" : ":" + wname);
    t.strata.push_back(Stratum{stratum, error_df, error_ss, error_ss / error_df});

    std::optional<SphericityTest> sph;
    if (wt.columns.size() >= 2) {
      sph = sphericity_test(fit.error_ssp, df_resid, W);
      if (sph) t.sphericity.push_back(Mauchly{wname, sph->mauchly_W, sph->mauchly_p});
      else
        t.notes.push_back("no sphericity test or correction for " + wname +
                          ": its error SSP matrix is singular (too few subjects or no variance)");
    }
    for (size_t b = wt.factors.empty() ? 1 : 0; b < model->terms.size(); ++b) {
      CompensatedSum ss;
      for (size_t k = 0; k < wt.columns.size(); ++k) ss.add(model->contrasts[b].ss(fit.cell_means[k]));
      Pending pe;
      Effect& e = pe.effect;
      const std::string bname = join_names(bf, model->terms[b]);
      e.name = bname.empty() ? wname : wname.empty() ? bname : bname + ":" + wname;
      e.df1 = static_cast<double>(model->contrasts[b].df()) * p;
      e.df2 = error_df;
      e.ss = ss.value();
      e.ms = e.ss / e.df1;
      e.F = safe_ratio(e.ms, error_ss / error_df);
      e.p = f_upper(e.F, e.df1, e.df2);
      e.partial_eta_sq = share(e.ss, e.ss + error_ss);
      e.error_term = stratum;
      if (sph) {
        auto corrected = [&](double eps, double uncapped) {
          if (std::isnan(eps)) return CorrectedTest{eps, uncapped, kNaN, kNaN, PValue{1.0, PValue::Kind::undefined}};
          return CorrectedTest{eps, uncapped, e.df1 * eps, e.df2 * eps, f_upper(e.F, e.df1 * eps, e.df2 * eps)};
        };
        e.greenhouse_geisser = corrected(sph->gg_epsilon, sph->gg_epsilon);
        e.huynh_feldt = corrected(sph->hf_epsilon, sph->hf_epsilon_uncapped);
      }
      for (size_t f : model->terms[b]) pe.factors.push_back(f);
      for (size_t f : wt.factors) pe.factors.push_back(bf.size() + f);
      effects.push_back(std::move(pe));
    }
  }

  // Generalized eta squared (afex): every stratum's error SS, plus the SS of
  // the effects that involve an observed factor other than this one.
  auto is_observed = [&](const Pending& pe) {
    return std::any_of(pe.factors.begin(), pe.factors.end(), [&](size_t f) {
      return std::find(options.observed.begin(), options.observed.end(), all[f]->name) != options.observed.end();
    });
  };
  CompensatedSum observed_ss;
  for (const auto& pe : effects)
    if (is_observed(pe)) observed_ss.add(pe.effect.ss);
  for (auto& pe : effects) {
    const double own = is_observed(pe) ? pe.effect.ss : 0.0;
    pe.effect.ges = share(pe.effect.ss, pe.effect.ss + total_error_ss + observed_ss.value() - own);
    t.effects.push_back(std::move(pe.effect));
  }
  if (!t.excluded.empty())
    t.notes.push_back("excluded " + std::to_string(t.excluded.size()) + " subject(s) with a missing " +
                      (wf.size() == 1 ? wf[0]->name + " level" : within_cells + " cell"));
  return t;
}

common::Result<AnovaTable> between_anova(const Dataset& data, SsType type) {
  if (!data.within.empty())
    return common::bad_input(data.source, "--within", "a between-subjects ANOVA takes no within-subjects factor");
  if (data.between.empty())
    return common::bad_input(data.source, "--between", "a between-subjects ANOVA needs a between-subjects factor");
  return factorial_anova(data, AnovaOptions{type, {}});
}

common::Result<AnovaTable> mixed_anova(const Dataset& data, SsType type) {
  if (data.within.empty())
    return common::bad_input(data.source, "--within", "a mixed ANOVA needs a within-subjects factor");
  return factorial_anova(data, AnovaOptions{type, {}});
}

common::Result<AnovaTable> run_anova(const Dataset& data, SsType type) {
  return factorial_anova(data, AnovaOptions{type, {}});
}

}  // namespace heritage::analysis
