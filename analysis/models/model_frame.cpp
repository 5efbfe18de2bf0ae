#include "analysis/models/model_frame.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>

namespace heritage::analysis::models {

namespace {

bool parse_number(std::string_view cell, double& out) {
  cell = trim_cell(cell);
  if (cell.empty()) return false;
  if (cell.front() == '+') cell.remove_prefix(1);
  const auto r = std::from_chars(cell.data(), cell.data() + cell.size(), out);
  return r.ec == std::errc() && r.ptr == cell.data() + cell.size() && std::isfinite(out);
}

// A factor's codes over the used rows, with the levels no used row has
// dropped (R's drop.unused.levels). Numeric columns become factors of their
// distinct values in numeric order (grouping variables).
struct UsedFactor {
  std::vector<std::uint32_t> codes;  // per used row
  std::vector<std::string> levels;
};

std::string number_text(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

UsedFactor used_factor(const DataColumn& c, std::span<const size_t> rows) {
  UsedFactor f;
  f.codes.reserve(rows.size());
  if (c.is_factor) {
    std::vector<std::int32_t> remap(c.levels.size(), -1);
    for (size_t r : rows) remap[static_cast<size_t>(c.codes[r])] = 0;
    std::int32_t next = 0;
    for (size_t l = 0; l < remap.size(); ++l)
      if (remap[l] == 0) {
        remap[l] = next++;
        f.levels.push_back(c.levels[l]);
      }
    for (size_t r : rows) f.codes.push_back(static_cast<std::uint32_t>(remap[static_cast<size_t>(c.codes[r])]));
    return f;
  }
  std::vector<double> distinct;
  distinct.reserve(rows.size());
  for (size_t r : rows) distinct.push_back(c.values[r]);
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  for (double v : distinct) f.levels.push_back(number_text(v));
  for (size_t r : rows)
    f.codes.push_back(static_cast<std::uint32_t>(std::lower_bound(distinct.begin(), distinct.end(), c.values[r]) -
                                                 distinct.begin()));
  return f;
}

common::Error no_column(const DataFrame& data, const std::string& name) {
  return common::bad_input(data.source, name, "no column named '" + name + "' (named in --formula)");
}

// One variable of a term as R codes it.
struct Part {
  const DataColumn* column = nullptr;
  bool factor = false;
  bool contrasts = true;  // factors: drop the first level
  UsedFactor used;
};

// R's TermCode: whether the factor `drop` of term `t` is coded by contrasts.
bool coded_by_contrasts(const std::vector<Term>& terms, size_t t, const std::string& drop) {
  std::vector<std::string> rest;
  for (const auto& v : terms[t].variables)
    if (v != drop) rest.push_back(v);
  if (rest.empty()) return true;
  for (size_t k = 0; k < t; ++k) {
    const auto& vars = terms[k].variables;
    if (std::all_of(rest.begin(), rest.end(),
                    [&](const std::string& v) { return std::find(vars.begin(), vars.end(), v) != vars.end(); }))
      return true;
  }
  return false;
}

}  // namespace

const DataColumn* DataFrame::find(std::string_view name) const {
  for (const auto& c : columns)
    if (c.name == name) return &c;
  return nullptr;
}

common::Result<DataFrame> data_frame_from_csv(const CsvTable& table, const std::vector<std::string>& columns,
                                              const std::vector<std::string>& as_factor) {
  DataFrame df;
  df.source = table.file();
  df.rows = table.rows();
  df.lines.resize(table.rows());
  for (size_t r = 0; r < table.rows(); ++r) df.lines[r] = table.line(r);
  std::vector<std::string> wanted = columns.empty() ? table.header() : columns;
  for (const auto& name : as_factor)
    if (!table.column(name))
      return common::bad_input(table.file(), name, "no column named '" + name + "' in the header (--factor)");
  for (const auto& name : wanted) {
    auto col = table.column(name);
    if (!col) return common::bad_input(table.file(), name, "no column named '" + name + "' in the header");
    DataColumn c;
    c.name = name;
    c.values.assign(table.rows(), std::numeric_limits<double>::quiet_NaN());
    bool numeric = true;
    for (size_t r = 0; r < table.rows(); ++r) {
      const auto cell = table.cell(r, *col);
      if (is_missing_cell(cell)) continue;
      double v = 0;
      if (!parse_number(cell, v)) {
        numeric = false;
        break;
      }
      c.values[r] = v;
    }
    const bool factor = !numeric || std::find(as_factor.begin(), as_factor.end(), name) != as_factor.end();
    if (factor) {
      c.is_factor = true;
      std::vector<std::string> texts;
      for (size_t r = 0; r < table.rows(); ++r) {
        const auto cell = table.cell(r, *col);
        if (!is_missing_cell(cell)) texts.emplace_back(trim_cell(cell));
      }
      std::sort(texts.begin(), texts.end());
      texts.erase(std::unique(texts.begin(), texts.end()), texts.end());
      if (numeric) {  // factor(x) of a numeric x: numeric order
        std::stable_sort(texts.begin(), texts.end(), [](const std::string& a, const std::string& b) {
          double x = 0, y = 0;
          parse_number(a, x);
          parse_number(b, y);
          return x < y;
        });
      }
      c.levels = texts;
      c.codes.assign(table.rows(), -1);
      std::map<std::string, std::int32_t, std::less<>> index;
      for (size_t l = 0; l < texts.size(); ++l) index.emplace(texts[l], static_cast<std::int32_t>(l));
      for (size_t r = 0; r < table.rows(); ++r) {
        const auto cell = table.cell(r, *col);
        if (!is_missing_cell(cell)) c.codes[r] = index.find(trim_cell(cell))->second;
      }
      c.values.clear();
    }
    df.columns.push_back(std::move(c));
  }
  return df;
}

common::Result<DesignMatrix> design_matrix(const TermList& terms, const DataFrame& data, std::span<const size_t> rows,
                                           bool drop_dependent) {
  DesignMatrix d;
  d.terms = terms.terms;
  d.intercept = terms.intercept;
  const size_t n = rows.size();
  std::vector<std::vector<double>> cols;
  if (terms.intercept) {
    cols.emplace_back(n, 1.0);
    d.names.push_back("(Intercept)");
    d.term_of_column.push_back(-1);
  }
  bool first_factor_pending = !terms.intercept;
  for (size_t t = 0; t < terms.terms.size(); ++t) {
    std::vector<Part> parts;
    for (const auto& v : terms.terms[t].variables) {
      const DataColumn* c = data.find(v);
      if (!c) return no_column(data, v);
      Part p;
      p.column = c;
      p.factor = c->is_factor;
      if (p.factor) {
        p.used = used_factor(*c, rows);
        p.contrasts = coded_by_contrasts(terms.terms, t, v);
        if (first_factor_pending) {
          p.contrasts = false;
          first_factor_pending = false;
        }
      }
      parts.push_back(std::move(p));
    }
    // The columns of the term: the product of each part's columns, the first part varying fastest.
    std::vector<std::vector<double>> term_cols{std::vector<double>(n, 1.0)};
    std::vector<std::string> term_names{""};
    for (const auto& p : parts) {
      std::vector<std::vector<double>> next_cols;
      std::vector<std::string> next_names;
      std::vector<std::pair<std::string, int>> own;  // name and level (-1: the covariate itself)
      if (!p.factor) own.emplace_back(p.column->name, -1);
      else
        for (size_t l = p.contrasts ? 1 : 0; l < p.used.levels.size(); ++l)
          own.emplace_back(p.column->name + p.used.levels[l], static_cast<int>(l));
      for (const auto& [own_name, level] : own)
        for (size_t k = 0; k < term_cols.size(); ++k) {
          std::vector<double> c(n);
          for (size_t i = 0; i < n; ++i) {
            const double v = level < 0 ? p.column->values[rows[i]] : (p.used.codes[i] == static_cast<std::uint32_t>(level) ? 1.0 : 0.0);
            c[i] = term_cols[k][i] * v;
          }
          next_cols.push_back(std::move(c));
          next_names.push_back(term_names[k].empty() ? own_name : term_names[k] + ":" + own_name);
        }
      term_cols = std::move(next_cols);
      term_names = std::move(next_names);
    }
    for (size_t k = 0; k < term_cols.size(); ++k) {
      cols.push_back(std::move(term_cols[k]));
      d.names.push_back(std::move(term_names[k]));
      d.term_of_column.push_back(static_cast<int>(t));
    }
  }
  std::vector<bool> keep(cols.size(), true);
  if (drop_dependent) {
    // Modified Gram-Schmidt with re-orthogonalisation, in column order.
    std::vector<std::vector<double>> basis;
    for (size_t j = 0; j < cols.size(); ++j) {
      std::vector<double> v = cols[j];
      double norm0 = 0;
      for (double x : v) norm0 += x * x;
      norm0 = std::sqrt(norm0);
      for (int pass = 0; pass < 2; ++pass)
        for (const auto& q : basis) {
          double dot = 0;
          for (size_t i = 0; i < n; ++i) dot += q[i] * v[i];
          for (size_t i = 0; i < n; ++i) v[i] -= dot * q[i];
        }
      double norm = 0;
      for (double x : v) norm += x * x;
      norm = std::sqrt(norm);
      if (norm0 == 0 || norm <= 1e-7 * norm0) {
        keep[j] = false;
        d.dropped.push_back(d.names[j]);
        continue;
      }
      for (double& x : v) x /= norm;
      basis.push_back(std::move(v));
    }
  }
  const auto kept = static_cast<Eigen::Index>(std::count(keep.begin(), keep.end(), true));
  d.X.resize(static_cast<Eigen::Index>(n), kept);
  std::vector<std::string> names;
  std::vector<int> term_of;
  Eigen::Index out = 0;
  for (size_t j = 0; j < cols.size(); ++j) {
    if (!keep[j]) continue;
    for (size_t i = 0; i < n; ++i) d.X(static_cast<Eigen::Index>(i), out) = cols[j][i];
    names.push_back(d.names[j]);
    term_of.push_back(d.term_of_column[j]);
    ++out;
  }
  d.names = std::move(names);
  d.term_of_column = std::move(term_of);
  return d;
}

common::Result<ModelFrame> build_model_frame(const Formula& formula, const DataFrame& data) {
  ModelFrame mf;
  mf.source = data.source;
  mf.response = formula.response_transform.empty() ? formula.response
                                                   : formula.response_transform + "(" + formula.response + ")";
  std::vector<const DataColumn*> used;
  for (const auto& v : formula.variables()) {
    const DataColumn* c = data.find(v);
    if (!c) return no_column(data, v);
    used.push_back(c);
  }
  const DataColumn& y = *used.front();
  if (y.is_factor)
    return common::bad_input(data.source, y.name, "the response '" + y.name + "' is not numeric (a cell is not a number)");
  for (size_t r = 0; r < data.rows; ++r) {
    bool missing = false;
    for (const DataColumn* c : used)
      if (c->is_factor ? c->codes[r] < 0 : std::isnan(c->values[r])) missing = true;
    if (missing) {
      ++mf.dropped_missing;
      continue;
    }
    mf.rows.push_back(r);
  }
  if (mf.rows.empty()) return common::bad_input(data.source, y.name, "no rows left without a missing value");
  mf.y.resize(static_cast<Eigen::Index>(mf.rows.size()));
  for (size_t i = 0; i < mf.rows.size(); ++i) {
    double v = y.values[mf.rows[i]];
    if (formula.response_transform == "log") {
      if (!(v > 0))
        return common::bad_input(data.source, "line " + std::to_string(data.lines[mf.rows[i]]),
                                 "log(" + y.name + ") of " + number_text(v) + ": the value must be > 0");
      v = std::log(v);
    }
    mf.y(static_cast<Eigen::Index>(i)) = v;
  }
  auto fixed = design_matrix(formula.fixed, data, mf.rows, true);
  if (!fixed) return fixed.error();
  mf.fixed = std::move(*fixed);
  for (const auto& rt : formula.random) {
    RandomBlock b;
    b.term = rt;
    auto effects = design_matrix(rt.effects, data, mf.rows, false);
    if (!effects) return effects.error();
    b.effects = std::move(*effects);
    b.group.label = rt.group_label();
    // The grouping factor: one level per combination of the variables' levels that occurs.
    std::vector<UsedFactor> parts;
    for (const auto& g : rt.group) parts.push_back(used_factor(*data.find(g), mf.rows));
    std::map<std::vector<std::uint32_t>, std::uint32_t> combos;
    std::vector<std::vector<std::uint32_t>> keys(mf.rows.size());
    for (size_t i = 0; i < mf.rows.size(); ++i) {
      for (const auto& p : parts) keys[i].push_back(p.codes[i]);
      combos.emplace(keys[i], 0);
    }
    std::uint32_t next = 0;
    for (auto& [key, code] : combos) {
      code = next++;
      std::string label;
      for (size_t k = 0; k < key.size(); ++k) label += (k ? ":" : "") + parts[k].levels[key[k]];
      b.group.levels.push_back(std::move(label));
    }
    b.group.codes.reserve(mf.rows.size());
    for (const auto& key : keys) b.group.codes.push_back(combos.find(key)->second);
    mf.random.push_back(std::move(b));
  }
  std::stable_sort(mf.random.begin(), mf.random.end(), [](const RandomBlock& a, const RandomBlock& b) {
    return a.group.levels.size() > b.group.levels.size();
  });
  return mf;
}

}  // namespace heritage::analysis::models
