#include "analysis/mixed_anova.hpp"

#include <cmath>
#include <limits>

#include "analysis/linear_model.hpp"

namespace heritage::analysis {

namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

using Matrix = std::vector<std::vector<double>>;

// log det of a symmetric positive definite matrix by Cholesky; -inf if singular.
double log_det_spd(Matrix m) {
  const size_t n = m.size();
  double log_det = 0.0;
  for (size_t j = 0; j < n; ++j) {
    double d = m[j][j];
    for (size_t k = 0; k < j; ++k) d -= m[j][k] * m[j][k];
    if (!(d > 0.0)) return -std::numeric_limits<double>::infinity();
    const double l = std::sqrt(d);
    m[j][j] = l;
    log_det += 2.0 * std::log(l);
    for (size_t i = j + 1; i < n; ++i) {
      double s = m[i][j];
      for (size_t k = 0; k < j; ++k) s -= m[i][k] * m[j][k];
      m[i][j] = s / l;
    }
  }
  return log_det;
}

// Mauchly's W and its p, as R's mauchly.test (stats:::mauchly.test.SSD) with
// orthonormal contrasts: E is the error SSP matrix on them, n its df.
Mauchly mauchly_test(const Matrix& E, double n) {
  const double p = static_cast<double>(E.size());
  double trace = 0.0;
  for (size_t i = 0; i < E.size(); ++i) trace += E[i][i];
  Mauchly m;
  const double log_w = log_det_spd(E) - p * std::log(trace / p);
  m.W = std::exp(log_w);
  const double rho = 1.0 - (2.0 * p * p + p + 2.0) / (6.0 * p * n);
  const double w2 = (p + 2.0) * (p - 1.0) * (p - 2.0) * (2.0 * p * p * p + 6.0 * p * p + 3.0 * p + 2.0) /
                    (288.0 * (n * p * rho) * (n * p * rho));
  const double z = -n * rho * log_w;
  const double f = p * (p + 1.0) / 2.0 - 1.0;
  const PValue p1 = chi_squared_upper(z, f);
  const PValue p2 = chi_squared_upper(z, f + 4.0);
  if (p1.kind != PValue::Kind::value) {
    m.p = p1;
  } else {
    m.p = PValue{p1.p + w2 * ((p2.kind == PValue::Kind::value ? p2.p : 0.0) - p1.p), PValue::Kind::value};
    if (m.p.p < kSmallestReportedP) m.p = PValue{kSmallestReportedP, PValue::Kind::underflow};
  }
  return m;
}

double safe_f(double ms, double mse) {
  if (mse > 0.0) return ms / mse;
  return ms > 0.0 ? std::numeric_limits<double>::infinity() : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

common::Result<AnovaTable> mixed_anova(const Dataset& data, SsType type) {
  if (!data.within) return common::bad_input(data.source, "--within", "a mixed ANOVA needs a within-subjects factor");
  if (!data.subject) return common::bad_input(data.source, "--subject", "a within-subjects factor needs the subject column");
  if (data.between.size() > 1)
    return common::bad_input(data.source, "--between",
                             "a design with a within factor takes at most one between-subjects factor");
  const Factor& w = *data.within;
  const SubjectIds& s = *data.subject;
  const Factor* g = data.between.empty() ? nullptr : &data.between[0];
  if (w.levels.size() < 2)
    return common::bad_input(data.source, w.name, "factor '" + w.name + "' has only one level ('" + w.levels[0] + "')");
  const size_t nb = w.levels.size();
  const size_t n_subj = s.size();

  std::vector<std::uint32_t> group(n_subj, kNone), group_row(n_subj, 0);
  std::vector<double> sum(n_subj * nb, 0.0), first(n_subj * nb, 0.0);
  std::vector<std::uint32_t> count(n_subj * nb, 0);
  for (size_t r = 0; r < data.rows(); ++r) {
    const std::uint32_t subj = s.codes[r];
    const std::uint32_t gl = g ? g->codes[r] : 0;
    if (group[subj] == kNone) {
      group[subj] = gl;
      group_row[subj] = static_cast<std::uint32_t>(r);
    } else if (group[subj] != gl) {
      return common::bad_input(data.source, g->name,
                               "subject '" + std::string(s.id(subj)) + "' has " + g->name + "=" + g->levels[group[subj]] +
                                   " at line " + std::to_string(data.lines[group_row[subj]]) + " but " + g->name + "=" +
                                   g->levels[gl] + " at line " + std::to_string(data.lines[r]));
    }
    const size_t k = subj * nb + w.codes[r];
    if (count[k] == 0) first[k] = data.dv[r];
    sum[k] += data.dv[r] - first[k];
    ++count[k];
  }

  AnovaTable t;
  t.design = "mixed";
  t.dv = data.dv_name;
  t.ss_type = type;
  if (g) t.between.push_back(g->name);
  t.within = w.name;

  // Orthonormal Helmert contrasts on the within levels.
  const size_t p = nb - 1;
  Matrix C(p, std::vector<double>(nb, 0.0));
  for (size_t k = 1; k <= p; ++k) {
    const double norm = std::sqrt(static_cast<double>(k * (k + 1)));
    for (size_t j = 0; j < k; ++j) C[k - 1][j] = 1.0 / norm;
    C[k - 1][k] = -static_cast<double>(k) / norm;
  }

  const size_t na = g ? g->levels.size() : 1;
  std::vector<std::vector<double>> d_of;   // per included subject: contrast scores
  std::vector<double> m_of;                 // per included subject: mean over within levels
  std::vector<std::uint32_t> g_of;
  size_t averaged = 0;
  std::vector<double> y(nb);
  for (size_t subj = 0; subj < n_subj; ++subj) {
    std::string missing;
    for (size_t j = 0; j < nb; ++j) {
      const size_t k = subj * nb + j;
      if (count[k] == 0) missing += (missing.empty() ? "" : ", ") + w.name + "=" + w.levels[j];
      else {
        y[j] = first[k] + sum[k] / count[k];
        if (count[k] > 1) ++averaged;
      }
    }
    if (!missing.empty()) {
      t.excluded.push_back(Exclusion{std::string(s.id(subj)), "no observation for " + missing});
      continue;
    }
    CompensatedSum ms;
    for (double v : y) ms.add(v - y[0]);
    m_of.push_back(y[0] + ms.value() / static_cast<double>(nb));
    std::vector<double> d(p, 0.0);
    for (size_t k = 0; k < p; ++k) {
      CompensatedSum acc;
      for (size_t j = 0; j < nb; ++j) acc.add(C[k][j] * y[j]);
      d[k] = acc.value();
    }
    d_of.push_back(std::move(d));
    g_of.push_back(group[subj]);
  }
  if (averaged > 0)
    t.notes.push_back("averaged replicate rows in " + std::to_string(averaged) + " subject x " + w.name + " cells");

  const size_t N = m_of.size();
  std::vector<double> n_j(na, 0.0);
  for (auto gl : g_of) n_j[gl] += 1.0;
  size_t groups_present = 0;
  for (double v : n_j) groups_present += v > 0 ? 1 : 0;
  if (g && groups_present < 2) {
    if (g->levels.size() < 2 || N == 0)
      return common::bad_input(data.source, g->name, "factor '" + g->name + "' has only one level" +
                                                         (g->levels.size() < 2 ? " ('" + g->levels[0] + "')" : ""));
    return common::bad_input(data.source, g->name,
                             "after excluding subjects with missing " + w.name + " levels, factor '" + g->name +
                                 "' has only one level left");
  }
  if (g)
    for (size_t j = 0; j < na; ++j)
      if (n_j[j] == 0)
        return common::bad_input(data.source, g->name,
                                 "level " + g->name + "=" + g->levels[j] + " has no complete subjects");
  const double df_subj = static_cast<double>(N) - static_cast<double>(na);
  if (df_subj < 1.0)
    return common::bad_input(data.source, s.name,
                             "zero residual degrees of freedom: " + std::to_string(N) + " complete subjects in " +
                                 std::to_string(na) + " groups");
  t.n_subjects = N;
  size_t n_obs = 0;
  {
    std::vector<bool> excluded_subject(n_subj, false);
    for (size_t subj = 0; subj < n_subj; ++subj)
      for (size_t j = 0; j < nb; ++j)
        if (count[subj * nb + j] == 0) excluded_subject[subj] = true;
    for (size_t r = 0; r < data.rows(); ++r) n_obs += excluded_subject[s.codes[r]] ? 0 : 1;
  }
  t.n_observations = n_obs;

  // Group means of the subject means and of the contrast scores.
  std::vector<CompensatedSum> gm(na);
  std::vector<std::vector<CompensatedSum>> gd(na, std::vector<CompensatedSum>(p));
  for (size_t i = 0; i < N; ++i) {
    gm[g_of[i]].add(m_of[i]);
    for (size_t k = 0; k < p; ++k) gd[g_of[i]][k].add(d_of[i][k]);
  }
  std::vector<double> mbar(na);
  Matrix dbar(na, std::vector<double>(p));
  for (size_t j = 0; j < na; ++j) {
    mbar[j] = gm[j].value() / n_j[j];
    for (size_t k = 0; k < p; ++k) dbar[j][k] = gd[j][k].value() / n_j[j];
  }
  CompensatedSum grand_m;
  std::vector<CompensatedSum> grand_d(p);
  for (size_t j = 0; j < na; ++j) {
    grand_m.add(n_j[j] * mbar[j]);
    for (size_t k = 0; k < p; ++k) grand_d[k].add(n_j[j] * dbar[j][k]);
  }
  const double Nd = static_cast<double>(N);
  const double mw = grand_m.value() / Nd;
  std::vector<double> dw(p);
  for (size_t k = 0; k < p; ++k) dw[k] = grand_d[k].value() / Nd;

  const double bd = static_cast<double>(nb);
  CompensatedSum ss_a, ss_s;
  for (size_t j = 0; j < na; ++j) ss_a.add(bd * n_j[j] * (mbar[j] - mw) * (mbar[j] - mw));
  for (size_t i = 0; i < N; ++i) {
    const double dlt = m_of[i] - mbar[g_of[i]];
    ss_s.add(bd * dlt * dlt);
  }
  Matrix E(p, std::vector<double>(p, 0.0));
  {
    std::vector<std::vector<CompensatedSum>> acc(p, std::vector<CompensatedSum>(p));
    std::vector<double> r(p);
    for (size_t i = 0; i < N; ++i) {
      for (size_t k = 0; k < p; ++k) r[k] = d_of[i][k] - dbar[g_of[i]][k];
      for (size_t k = 0; k < p; ++k)
        for (size_t l = 0; l <= k; ++l) acc[k][l].add(r[k] * r[l]);
    }
    for (size_t k = 0; k < p; ++k)
      for (size_t l = 0; l <= k; ++l) E[k][l] = E[l][k] = acc[k][l].value();
  }
  double ss_err = 0.0;
  for (size_t k = 0; k < p; ++k) ss_err += E[k][k];

  double ss_b = 0.0;
  if (type == SsType::type3) {
    // Unweighted mean of the group means (sum-to-zero coding).
    double inv_n = 0.0;
    for (size_t j = 0; j < na; ++j) inv_n += 1.0 / n_j[j];
    const double var_factor = inv_n / (static_cast<double>(na) * static_cast<double>(na));
    for (size_t k = 0; k < p; ++k) {
      double u = 0.0;
      for (size_t j = 0; j < na; ++j) u += dbar[j][k];
      u /= static_cast<double>(na);
      ss_b += u * u / var_factor;
    }
  } else {
    for (size_t k = 0; k < p; ++k) ss_b += Nd * dw[k] * dw[k];
  }
  CompensatedSum ss_ab_sum;
  for (size_t j = 0; j < na; ++j)
    for (size_t k = 0; k < p; ++k) ss_ab_sum.add(n_j[j] * (dbar[j][k] - dw[k]) * (dbar[j][k] - dw[k]));
  const double ss_ab = ss_ab_sum.value();

  const double df_a = static_cast<double>(na) - 1.0;
  const double df_b = static_cast<double>(p);
  const double df_ab = df_a * df_b;
  const double df_err = df_subj * df_b;
  const double ges_denominator = ss_s.value() + ss_err;

  std::optional<Mauchly> sphericity;
  double gg = 1.0, hf = 1.0;
  if (p >= 2) {
    Mauchly mt = mauchly_test(E, df_subj);
    mt.effect = w.name;
    double tr = 0.0, tr2 = 0.0;
    for (size_t k = 0; k < p; ++k) {
      tr += E[k][k];
      for (size_t l = 0; l < p; ++l) tr2 += E[k][l] * E[l][k];
    }
    const double pd = static_cast<double>(p);
    gg = tr2 > 0.0 ? tr * tr / (pd * tr2) : 1.0;
    hf = ((df_subj + 1.0) * pd * gg - 2.0) / (pd * (df_subj - pd * gg));
    if (!(hf <= 1.0) || hf < 0.0) hf = hf < 0.0 ? gg : 1.0;
    sphericity = mt;
  }

  auto effect = [&](std::string name, double ss, double df1, double ss_e, double df_e, std::string term,
                    bool within_term) {
    Effect e;
    e.name = std::move(name);
    e.df1 = df1;
    e.df2 = df_e;
    e.ss = ss;
    e.ms = ss / df1;
    e.F = safe_f(e.ms, ss_e / df_e);
    e.p = f_upper(e.F, df1, df_e);
    e.partial_eta_sq = ss + ss_e > 0.0 ? ss / (ss + ss_e) : 0.0;
    e.ges = ss + ges_denominator > 0.0 ? ss / (ss + ges_denominator) : 0.0;
    e.error_term = std::move(term);
    if (within_term && sphericity) {
      e.greenhouse_geisser = CorrectedTest{gg, df1 * gg, df_e * gg, f_upper(e.F, df1 * gg, df_e * gg)};
      e.huynh_feldt = CorrectedTest{hf, df1 * hf, df_e * hf, f_upper(e.F, df1 * hf, df_e * hf)};
    }
    return e;
  };
  const std::string subj_stratum = g ? s.name + ":" + g->name : s.name;
  const std::string within_stratum = g ? s.name + ":" + g->name + ":" + w.name : s.name + ":" + w.name;
  if (g) t.effects.push_back(effect(g->name, ss_a.value(), df_a, ss_s.value(), df_subj, subj_stratum, false));
  t.effects.push_back(effect(w.name, ss_b, df_b, ss_err, df_err, within_stratum, true));
  if (g) t.effects.push_back(effect(g->name + ":" + w.name, ss_ab, df_ab, ss_err, df_err, within_stratum, true));
  t.strata.push_back(Stratum{subj_stratum, df_subj, ss_s.value(), ss_s.value() / df_subj});
  t.strata.push_back(Stratum{within_stratum, df_err, ss_err, ss_err / df_err});
  if (sphericity) t.sphericity.push_back(*sphericity);
  if (!t.excluded.empty())
    t.notes.push_back("excluded " + std::to_string(t.excluded.size()) + " subject(s) with a missing " + w.name +
                      " level");
  return t;
}

}  // namespace heritage::analysis
