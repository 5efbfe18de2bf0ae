// The power-sim result: per-cell summaries (power with its Clopper-Pearson
// interval, effect size, distribution of p), the JSON of a run and of a
// shard, the merge of shards, and the power curve.
#include <boost/math/distributions/beta.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <ostream>

#include "analysis/report.hpp"
#include "analysis/svg_plot.hpp"
#include "study/power/normal_model.hpp"
#include "study/power/power_sim.hpp"

namespace heritage::study::power {

namespace {

constexpr const char* kRunFormat = "heritage-power-sim";
constexpr const char* kShardFormat = "heritage-power-sim-shard";
constexpr int kFormatVersion = 1;
constexpr int kHistogramBins = 20;

struct Cell {
  int participants = 0;
  std::optional<double> vary_value;
};

// Cells in (vary value, N) order: task k = c * replicates + r.
std::vector<Cell> cells_of(const RunIdentity& id) {
  std::vector<Cell> out;
  const std::vector<std::optional<double>> values =
      id.vary ? std::vector<std::optional<double>>(id.vary->values.begin(), id.vary->values.end())
              : std::vector<std::optional<double>>{std::nullopt};
  for (const auto& v : values)
    for (int n : id.participants) out.push_back(Cell{n, v});
  return out;
}

// Clopper-Pearson (exact) 95 % interval of k successes in n trials.
std::pair<double, double> clopper_pearson(int k, int n) {
  using boost::math::beta_distribution;
  const double lo = k == 0 ? 0.0 : quantile(beta_distribution<double>(k, n - k + 1), 0.025);
  const double hi = k == n ? 1.0 : quantile(beta_distribution<double>(k + 1, n - k), 0.975);
  return {lo, hi};
}

// The q-quantile of sorted values (R's type 7).
double quantile7(const std::vector<double>& sorted, double q) {
  const double h = (static_cast<double>(sorted.size()) - 1.0) * q;
  const auto lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

nlohmann::json number_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }
double number_or_nan(const nlohmann::json& j) {
  return j.is_number() ? j.get<double>() : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

nlohmann::json to_json(const RunIdentity& id) {
  nlohmann::json effects = nlohmann::json::array();
  for (const auto& e : id.effects) effects.push_back({{"id", e.id()}, {"dv", e.dv}, {"effect", e.effect}, {"scope", e.scope}});
  nlohmann::json vary = nullptr;
  if (id.vary) vary = {{"name", id.vary->name}, {"values", id.vary->values}};
  return {{"protocol_id", id.protocol_id}, {"protocol_sha256", id.protocol_sha256}, {"mode", id.mode},
          {"validate", id.validate},       {"participants", id.participants},      {"replicates", id.replicates},
          {"seed", id.seed},               {"vary", vary},                         {"alpha", id.alpha},
          {"effects", effects},            {"effects_from", id.effects_from},
          {"not_simulated", id.not_simulated}, {"fast_path", id.fast_path}};
}

common::Result<RunIdentity> identity_from_json(const nlohmann::json& j, const std::string& file) {
  try {
    RunIdentity id;
    id.protocol_id = j.at("protocol_id").get<std::string>();
    id.protocol_sha256 = j.at("protocol_sha256").get<std::string>();
    id.mode = j.at("mode").get<std::string>();
    id.validate = j.at("validate");
    id.participants = j.at("participants").get<std::vector<int>>();
    id.replicates = j.at("replicates").get<int>();
    id.seed = j.at("seed").get<std::uint64_t>();
    if (!j.at("vary").is_null())
      id.vary = VarySpec{j["vary"].at("name").get<std::string>(), j["vary"].at("values").get<std::vector<double>>()};
    id.alpha = j.at("alpha").get<double>();
    for (const auto& e : j.at("effects"))
      id.effects.push_back(PlannedEffect{e.at("dv").get<std::string>(), e.at("effect").get<std::string>(),
                                         e.at("scope").get<std::string>()});
    id.effects_from = j.at("effects_from").get<std::string>();
    id.not_simulated = j.at("not_simulated").get<std::vector<std::string>>();
    id.fast_path = j.at("fast_path");
    if (id.replicates < 1 || id.participants.empty()) return common::bad_input(file, "/identity", "has no tasks");
    return id;
  } catch (const nlohmann::json::exception& e) {
    return common::bad_input(file, "/identity", std::string("is not a power-sim run identity: ") + e.what());
  }
}

namespace {

EffectPower summarise_effect(const PowerSimResult& result, size_t cell, size_t effect) {
  const RunIdentity& id = result.identity;
  EffectPower ep;
  ep.id = id.effects[effect].id();
  ep.replicates = id.replicates;
  std::vector<double> ps;
  double es_sum = 0;
  int es_n = 0;
  ep.p_histogram.assign(kHistogramBins, 0);
  for (int r = 0; r < id.replicates; ++r) {
    const ReplicateOutcome& o = *result.outcomes[cell * static_cast<size_t>(id.replicates) + static_cast<size_t>(r)];
    const EffectOutcome& e = o.effects.at(effect);
    if (!std::isfinite(e.p)) {
      ++ep.undefined;
      continue;
    }
    ps.push_back(e.p);
    if (e.p < id.alpha) ++ep.significant;
    const int bin = std::clamp(static_cast<int>(e.p * kHistogramBins), 0, kHistogramBins - 1);
    ++ep.p_histogram[static_cast<size_t>(bin)];
    if (std::isfinite(e.effect_size)) {
      es_sum += e.effect_size;
      ++es_n;
    }
  }
  ep.power = static_cast<double>(ep.significant) / ep.replicates;
  std::tie(ep.ci_low, ep.ci_high) = clopper_pearson(ep.significant, ep.replicates);
  ep.mean_effect_size = es_n ? es_sum / es_n : std::numeric_limits<double>::quiet_NaN();
  std::sort(ps.begin(), ps.end());
  if (!ps.empty())
    for (int d = 1; d <= 9; ++d) ep.p_deciles.push_back(quantile7(ps, d / 10.0));
  return ep;
}

}  // namespace

bool PowerSimResult::complete() const {
  for (size_t k = 0; k < outcomes.size(); ++k)
    if (static_cast<int>(k % static_cast<size_t>(shard_count)) == shard_index && !outcomes[k]) return false;
  return true;
}

std::vector<CellResult> summarise(const PowerSimResult& result) {
  std::vector<CellResult> out;
  const auto cells = cells_of(result.identity);
  // The validation mode's model, for the analytic power beside the simulated one.
  std::optional<NormalModel> model;
  if (result.identity.mode == "validate-normal") {
    auto m = parse_normal_model("f=" + analysis::number_text(result.identity.validate.at("f").get<double>(), "%.17g") +
                                ",design=" + result.identity.validate.at("design").get<std::string>());
    if (m) model = *m;
  }
  for (size_t c = 0; c < cells.size(); ++c) {
    CellResult cell;
    cell.participants = cells[c].participants;
    cell.vary_value = cells[c].vary_value;
    for (size_t e = 0; e < result.identity.effects.size(); ++e) {
      cell.effects.push_back(summarise_effect(result, c, e));
      if (!model) continue;
      auto analytic = analytic_power(*model, result.identity.effects[e], result.identity.alpha, cell.participants);
      if (analytic) cell.effects.back().analytic_power = *analytic;
    }
    double sim = 0;
    for (int r = 0; r < result.identity.replicates; ++r)
      sim += result.outcomes[c * static_cast<size_t>(result.identity.replicates) + static_cast<size_t>(r)]->simulated_s;
    cell.simulated_s = sim / result.identity.replicates;
    out.push_back(std::move(cell));
  }
  return out;
}

nlohmann::json to_json(const EffectPower& e) {
  nlohmann::json j{{"effect", e.id},
                   {"replicates", e.replicates},
                   {"undefined", e.undefined},
                   {"significant", e.significant},
                   {"power", e.power},
                   {"power_ci95", {e.ci_low, e.ci_high}},
                   {"mean_partial_eta_sq", number_or_null(e.mean_effect_size)},
                   {"p_deciles", e.p_deciles},
                   {"p_histogram", {{"bin_width", 1.0 / kHistogramBins}, {"counts", e.p_histogram}}}};
  if (e.analytic_power) j["analytic_power"] = *e.analytic_power;
  return j;
}

nlohmann::json to_json(const PowerSimResult& result) {
  nlohmann::json cells = nlohmann::json::array();
  for (const CellResult& c : summarise(result)) {
    nlohmann::json effects = nlohmann::json::array();
    for (const auto& e : c.effects) effects.push_back(to_json(e));
    nlohmann::json cell{{"participants", c.participants}, {"simulated_s_per_replicate", c.simulated_s}, {"effects", effects}};
    if (c.vary_value) cell["vary_value"] = *c.vary_value;
    cells.push_back(std::move(cell));
  }
  return {{"format", kRunFormat}, {"version", kFormatVersion}, {"identity", to_json(result.identity)}, {"cells", cells}};
}

nlohmann::json shard_to_json(const PowerSimResult& result) {
  nlohmann::json outcomes = nlohmann::json::array();
  for (size_t k = 0; k < result.outcomes.size(); ++k) {
    if (!result.outcomes[k]) continue;
    const ReplicateOutcome& o = *result.outcomes[k];
    nlohmann::json p = nlohmann::json::array(), es = nlohmann::json::array();
    for (const auto& e : o.effects) {
      p.push_back(number_or_null(e.p));
      es.push_back(number_or_null(e.effect_size));
    }
    outcomes.push_back({{"task", k}, {"p", p}, {"es", es}, {"ticks", o.ticks}, {"simulated_s", o.simulated_s}});
  }
  return {{"format", kShardFormat},
          {"version", kFormatVersion},
          {"identity", to_json(result.identity)},
          {"shard", {{"index", result.shard_index}, {"count", result.shard_count}}},
          {"outcomes", outcomes}};
}

common::Result<PowerSimResult> shard_from_json(const nlohmann::json& j, const std::string& file) {
  if (!j.is_object() || j.value("format", "") != kShardFormat)
    return common::bad_input(file, "/format", std::string("is not a power-sim shard (\"") + kShardFormat + "\")");
  if (j.value("version", 0) != kFormatVersion)
    return common::bad_input(file, "/version", "must be " + std::to_string(kFormatVersion));
  auto id = identity_from_json(j.value("identity", nlohmann::json()), file);
  HERITAGE_TRY(id);
  PowerSimResult r;
  r.identity = std::move(*id);
  const size_t tasks = cells_of(r.identity).size() * static_cast<size_t>(r.identity.replicates);
  r.outcomes.resize(tasks);
  try {
    r.shard_index = j.at("shard").at("index").get<int>();
    r.shard_count = j.at("shard").at("count").get<int>();
    if (r.shard_count < 1 || r.shard_index < 0 || r.shard_index >= r.shard_count)
      return common::bad_input(file, "/shard", "index must be in [0, count)");
    for (const auto& o : j.at("outcomes")) {
      const auto k = o.at("task").get<size_t>();
      if (k >= tasks || static_cast<int>(k % static_cast<size_t>(r.shard_count)) != r.shard_index || r.outcomes[k])
        return common::bad_input(file, "/outcomes", "task " + std::to_string(k) + " is not one of this shard's, or repeats");
      ReplicateOutcome out;
      const auto& p = o.at("p");
      const auto& es = o.at("es");
      if (p.size() != r.identity.effects.size() || es.size() != p.size())
        return common::bad_input(file, "/outcomes", "task " + std::to_string(k) + " has the wrong number of effects");
      for (size_t e = 0; e < p.size(); ++e) out.effects.push_back({number_or_nan(p[e]), number_or_nan(es[e])});
      out.ticks = o.at("ticks").get<std::uint64_t>();
      out.simulated_s = o.at("simulated_s").get<double>();
      r.outcomes[k] = std::move(out);
    }
  } catch (const nlohmann::json::exception& e) {
    return common::bad_input(file, "/outcomes", std::string("is malformed: ") + e.what());
  }
  return r;
}

common::Result<PowerSimResult> merge(const std::vector<PowerSimResult>& shards, const std::vector<std::string>& files) {
  if (shards.empty()) return common::bad_input("merge", "", "no shard files given");
  const nlohmann::json first = to_json(shards[0].identity);
  const int count = shards[0].shard_count;
  PowerSimResult merged;
  merged.identity = shards[0].identity;
  merged.outcomes.resize(shards[0].outcomes.size());
  std::vector<std::string> seen(static_cast<size_t>(count));
  for (size_t s = 0; s < shards.size(); ++s) {
    const auto& sh = shards[s];
    const std::string& file = files.at(s);
    if (to_json(sh.identity) != first)
      return common::bad_input(file, "/identity", "is a shard of a different run than " + files[0]);
    if (sh.shard_count != count)
      return common::bad_input(file, "/shard/count", "is " + std::to_string(sh.shard_count) + ", " + files[0] + " has " +
                                                          std::to_string(count));
    auto& owner = seen[static_cast<size_t>(sh.shard_index)];
    if (!owner.empty())
      return common::bad_input(file, "/shard/index", "shard " + std::to_string(sh.shard_index) + " is also in " + owner);
    owner = file;
    if (!sh.complete())
      return common::bad_input(file, "/outcomes", "shard " + std::to_string(sh.shard_index) + " is incomplete (resume it)");
    for (size_t k = 0; k < sh.outcomes.size(); ++k)
      if (sh.outcomes[k]) merged.outcomes[k] = sh.outcomes[k];
  }
  for (int i = 0; i < count; ++i)
    if (seen[static_cast<size_t>(i)].empty())
      return common::bad_input("merge", "", "shard " + std::to_string(i) + " of " + std::to_string(count) + " is missing");
  return merged;
}

common::Status write_power_svg(std::ostream& os, const PowerSimResult& result, const std::vector<std::string>& effect_ids) {
  analysis::XyPlot plot;
  plot.title = "Power by simulation: " + result.identity.protocol_id + " (" +
               std::to_string(result.identity.replicates) + " replicates per N)";
  plot.x_label = "participants (N)";
  plot.y_label = "power (p < " + analysis::number_text(result.identity.alpha, "%g") + "), 95% CI dashed";
  plot.horizontal.push_back(analysis::XyMark{0.8, "0.80"});
  const auto cells = summarise(result);
  for (size_t e = 0; e < result.identity.effects.size(); ++e) {
    const std::string id = result.identity.effects[e].id();
    if (!effect_ids.empty() && std::find(effect_ids.begin(), effect_ids.end(), id) == effect_ids.end()) continue;
    std::map<std::optional<double>, std::array<analysis::XySeries, 3>> by_value;
    for (const CellResult& c : cells) {
      auto& s = by_value[c.vary_value];
      const EffectPower& p = c.effects[e];
      s[0].points.emplace_back(c.participants, p.power);
      s[1].points.emplace_back(c.participants, p.ci_low);
      s[2].points.emplace_back(c.participants, p.ci_high);
    }
    for (auto& [value, s] : by_value) {
      std::string name = id;
      if (value) name += " (" + result.identity.vary->name + " = " + analysis::number_text(*value, "%g") + ")";
      s[0].name = name;
      s[1].name = name + " CI low";
      s[2].name = name + " CI high";
      s[1].dashed = s[2].dashed = true;
      for (auto& series : s) plot.series.push_back(std::move(series));
    }
  }
  if (plot.series.empty()) return common::bad_input("--plot-effect", "", "names no effect of the run");
  return analysis::write_xy_svg(os, plot);
}

}  // namespace heritage::study::power
