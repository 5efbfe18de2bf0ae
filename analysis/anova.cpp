#include "analysis/anova.hpp"

#include <cmath>
#include <limits>
#include <span>
#include <string>

#include "analysis/bulk_memory.hpp"
#include "analysis/linear_model.hpp"
#include "analysis/mixed_anova.hpp"

namespace heritage::analysis {

namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

// One observation per subject (rows averaged) with its between cell. Views
// of the rows themselves when every subject has one row (or there is no
// subject column), so a million-row table is not copied. Otherwise views of
// own_*, which stay valid when Units moves (a vector's move keeps its buffer).
struct Units {
  std::span<const double> value;
  std::span<const std::uint32_t> cell;
  std::vector<double> own_value;
  std::vector<std::uint32_t> own_cell;
  size_t averaged_subjects = 0;
};

common::Result<Units> collect_units(const Dataset& data, const std::vector<std::uint32_t>& row_cell,
                                    const std::vector<std::string>& cell_names) {
  Units u;
  // Every row has a subject code, so as many subjects as rows means one row each.
  if (!data.subject || data.subject->size() == data.rows()) {
    u.value = data.dv;
    u.cell = row_cell;
    return u;
  }
  const SubjectIds& s = *data.subject;
  const size_t n_subj = s.size();
  std::vector<std::uint32_t> cell(n_subj, kNone), count(n_subj, 0), first_row(n_subj, 0);
  std::vector<double> first(n_subj, 0.0), shifted_sum(n_subj, 0.0);
  for (size_t r = 0; r < data.rows(); ++r) {
    const std::uint32_t subj = s.codes[r];
    if (cell[subj] == kNone) {
      cell[subj] = row_cell[r];
      first[subj] = data.dv[r];
      first_row[subj] = static_cast<std::uint32_t>(r);
    } else if (cell[subj] != row_cell[r]) {
      return common::bad_input(
          data.source, s.name,
          "subject '" + std::string(s.id(subj)) + "' is in two between-subjects cells (" + cell_names[cell[subj]] + " at line " +
              std::to_string(data.lines[first_row[subj]]) + ", " + cell_names[row_cell[r]] + " at line " +
              std::to_string(data.lines[r]) + ")");
    }
    ++count[subj];
    shifted_sum[subj] += data.dv[r] - first[subj];
  }
  u.own_value.resize(n_subj);
  for (size_t j = 0; j < n_subj; ++j) {
    u.own_value[j] = count[j] == 1 ? first[j] : first[j] + shifted_sum[j] / count[j];
    if (count[j] > 1) ++u.averaged_subjects;
  }
  u.own_cell = std::move(cell);
  u.value = u.own_value;
  u.cell = u.own_cell;
  return u;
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

DesignColumns join(std::initializer_list<const DesignColumns*> parts) {
  DesignColumns out;
  for (const auto* p : parts) out.insert(out.end(), p->begin(), p->end());
  return out;
}

Effect make_effect(std::string name, double ss, double df1, double ss_error, double df_error) {
  Effect e;
  e.name = std::move(name);
  e.df1 = df1;
  e.df2 = df_error;
  e.ss = ss;
  e.ms = ss / df1;
  const double mse = ss_error / df_error;
  if (mse > 0.0) e.F = e.ms / mse;
  else e.F = e.ms > 0.0 ? std::numeric_limits<double>::infinity() : std::numeric_limits<double>::quiet_NaN();
  e.p = f_upper(e.F, df1, df_error);
  const double denom = ss + ss_error;
  e.partial_eta_sq = denom > 0.0 ? ss / denom : 0.0;
  e.ges = e.partial_eta_sq;  // between-only: the only error SS is the residual
  e.error_term = "residual";
  return e;
}

}  // namespace

common::Result<AnovaTable> between_anova(const Dataset& data, SsType type) {
  const size_t nf = data.between.size();
  if (nf < 1 || nf > 2)
    return common::bad_input(data.source, "--between", "a between-subjects ANOVA needs one or two factors");
  for (const auto& f : data.between)
    if (f.levels.size() < 2)
      return common::bad_input(data.source, f.name,
                               "factor '" + f.name + "' has only one level ('" + f.levels.front() + "')");
  const size_t a = data.between[0].levels.size();
  const size_t b = nf == 2 ? data.between[1].levels.size() : 1;
  const size_t n_cells = a * b;
  std::vector<std::uint32_t> row_cell;
  reserve_bulk(row_cell, data.rows());
  if (nf == 2)
    for (size_t r = 0; r < data.rows(); ++r)
      row_cell.push_back(data.between[0].codes[r] * static_cast<std::uint32_t>(b) + data.between[1].codes[r]);
  else
    row_cell = data.between[0].codes;
  std::vector<std::string> cell_names(n_cells);
  for (size_t i = 0; i < a; ++i)
    for (size_t j = 0; j < b; ++j)
      cell_names[i * b + j] = data.between[0].name + "=" + data.between[0].levels[i] +
                              (nf == 2 ? ", " + data.between[1].name + "=" + data.between[1].levels[j] : "");

  auto units = collect_units(data, row_cell, cell_names);
  if (!units) return units.error();

  // Cell sizes, means (shifted by each cell's first value so that constant
  // cells give exact means) and within-cell SS.
  std::vector<double> count(n_cells, 0.0), first(n_cells, 0.0);
  std::vector<bool> seen(n_cells, false);
  std::vector<CompensatedSum> sums(n_cells);
  for (size_t i = 0; i < units->value.size(); ++i) {
    const std::uint32_t c = units->cell[i];
    if (c == kNone) continue;
    if (!seen[c]) {
      seen[c] = true;
      first[c] = units->value[i];
    }
    count[c] += 1.0;
    sums[c].add(units->value[i] - first[c]);
  }
  std::vector<double> mean(n_cells, 0.0);
  for (size_t c = 0; c < n_cells; ++c)
    if (count[c] > 0) mean[c] = first[c] + sums[c].value() / count[c];
  CompensatedSum ss_within_sum;
  for (size_t i = 0; i < units->value.size(); ++i) {
    const std::uint32_t c = units->cell[i];
    if (c == kNone) continue;
    const double d = units->value[i] - mean[c];
    ss_within_sum.add(d * d);
  }
  const double ss_within = ss_within_sum.value();

  std::vector<size_t> present;
  size_t n_units = 0;
  for (size_t c = 0; c < n_cells; ++c) {
    if (count[c] > 0) {
      present.push_back(c);
      n_units += static_cast<size_t>(count[c]);
    } else if (type == SsType::type3) {
      return common::bad_input(data.source, data.between.back().name,
                               "cell " + cell_names[c] + " has no observations; Type III sums of squares need every cell "
                               "(use --ss-type 2 or 1)");
    }
  }
  const double df_resid = static_cast<double>(n_units) - static_cast<double>(present.size());
  if (df_resid < 1.0)
    return common::bad_input(data.source, data.dv_name,
                             "zero residual degrees of freedom: " + std::to_string(n_units) + " observations in " +
                                 std::to_string(present.size()) + " cells (each cell needs replicates)");

  const size_t m = present.size();
  std::vector<double> w(m), y(m);
  std::vector<std::uint32_t> la(m), lb(m);
  for (size_t k = 0; k < m; ++k) {
    w[k] = count[present[k]];
    y[k] = mean[present[k]];
    la[k] = static_cast<std::uint32_t>(present[k] / b);
    lb[k] = static_cast<std::uint32_t>(present[k] % b);
  }
  const DesignColumns intercept{std::vector<double>(m, 1.0)};
  const DesignColumns A = sum_columns(la, a);

  AnovaTable t;
  t.design = "between";
  t.dv = data.dv_name;
  t.ss_type = type;
  for (const auto& f : data.between) t.between.push_back(f.name);
  t.n_subjects = n_units;
  t.n_observations = data.rows();
  if (units->averaged_subjects > 0)
    t.notes.push_back("averaged the rows of " + std::to_string(units->averaged_subjects) +
                      " subjects with more than one observation");

  auto fit = [&](const DesignColumns& cols) { return fit_cells(cols, w, y); };
  auto effect = [&](std::string name, const CellFit& big, const CellFit& small) {
    return make_effect(std::move(name), ss_between_fits(big, small), static_cast<double>(big.rank - small.rank),
                       ss_within, df_resid);
  };

  if (nf == 1) {
    const CellFit f0 = fit(intercept), f1 = fit(join({&intercept, &A}));
    t.effects.push_back(effect(data.between[0].name, f1, f0));
  } else {
    const DesignColumns B = sum_columns(lb, b);
    const DesignColumns AB = product(A, B);
    const std::string na = data.between[0].name, nb = data.between[1].name, nab = na + ":" + nb;
    const CellFit f1 = fit(intercept);
    const CellFit fa = fit(join({&intercept, &A}));
    const CellFit fb = fit(join({&intercept, &B}));
    const CellFit fab = fit(join({&intercept, &A, &B}));
    const CellFit full = fit(join({&intercept, &A, &B, &AB}));
    if (full.rank == fab.rank)
      return common::bad_input(data.source, nab, "the interaction " + nab + " cannot be estimated from the cells present");
    switch (type) {
      case SsType::type1:
        t.effects.push_back(effect(na, fa, f1));
        t.effects.push_back(effect(nb, fab, fa));
        break;
      case SsType::type2:
        t.effects.push_back(effect(na, fab, fb));
        t.effects.push_back(effect(nb, fab, fa));
        break;
      case SsType::type3: {
        const CellFit no_a = fit(join({&intercept, &B, &AB}));
        const CellFit no_b = fit(join({&intercept, &A, &AB}));
        t.effects.push_back(effect(na, full, no_a));
        t.effects.push_back(effect(nb, full, no_b));
        break;
      }
    }
    t.effects.push_back(effect(nab, full, fab));
    if (full.rank < n_cells)
      t.notes.push_back("the design has " + std::to_string(n_cells - m) + " empty cell(s); the interaction has " +
                        std::to_string(full.rank - fab.rank) + " df");
  }
  t.strata.push_back(Stratum{"residual", df_resid, ss_within, ss_within / df_resid});
  return t;
}

common::Result<AnovaTable> run_anova(const Dataset& data, SsType type) {
  if (data.within) return mixed_anova(data, type);
  return between_anova(data, type);
}

}  // namespace heritage::analysis
