#include "study/power/normal_model.hpp"

#include <boost/random/normal_distribution.hpp>

#include <cmath>
#include <sstream>

#include "analysis/anova.hpp"
#include "analysis/power.hpp"
#include "study/participants/population.hpp"
#include "study/power/planned_effects.hpp"

namespace heritage::study::power {

namespace {

constexpr const char* kFlag = "--validate-normal";

std::string factor_name(size_t i) { return std::string(1, static_cast<char>('A' + i)); }

// Factor i's linear contrast at a level, with mean 0 and mean square 1 over the levels.
double contrast(int levels, int level) {
  const double mid = 0.5 * (levels - 1);
  double ms = 0;
  for (int l = 0; l < levels; ++l) ms += (l - mid) * (l - mid);
  ms /= levels;
  return (level - mid) / std::sqrt(ms);
}

// The factors of an effect ("A:B" -> {0, 1}).
std::vector<size_t> factors_of(const std::string& effect) {
  std::vector<size_t> out;
  for (size_t i = 0; i < effect.size(); i += 2) out.push_back(static_cast<size_t>(effect[i] - 'A'));
  return out;
}

}  // namespace

common::Result<NormalModel> parse_normal_model(const std::string& text) {
  NormalModel m;
  bool have_f = false;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) return common::bad_input(kFlag, item, "expected KEY=VALUE (f=0.25,design=2x2)");
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    if (key == "f") {
      char* end = nullptr;
      m.f = std::strtod(value.c_str(), &end);
      if (value.empty() || *end != '\0' || !(m.f > 0 && m.f <= 10))
        return common::bad_input(kFlag, "f", "'" + value + "' is not an effect size in (0, 10]");
      have_f = true;
    } else if (key == "design") {
      m.levels.clear();
      std::stringstream d(value);
      for (std::string part; std::getline(d, part, 'x');) {
        char* end = nullptr;
        const long k = std::strtol(part.c_str(), &end, 10);
        if (part.empty() || *end != '\0' || k < 2 || k > 10)
          return common::bad_input(kFlag, "design", "'" + value + "' is not a design such as 2x2 (2-10 levels per factor)");
        m.levels.push_back(static_cast<int>(k));
      }
      if (m.levels.empty() || m.levels.size() > 4)
        return common::bad_input(kFlag, "design", "'" + value + "' must cross 1 to 4 factors (e.g. 2x2)");
    } else {
      return common::bad_input(kFlag, key, "unknown key (f, design)");
    }
  }
  if (!have_f) return common::bad_input(kFlag, "f", "is required (f=0.25,design=2x2)");
  return m;
}

int cells(const NormalModel& model) {
  int c = 1;
  for (int k : model.levels) c *= k;
  return c;
}

std::vector<PlannedEffect> normal_model_effects(const NormalModel& model) {
  // Main effects first, then interactions by order, as the ANOVA lists them.
  const size_t k = model.levels.size();
  std::vector<PlannedEffect> out;
  for (size_t order = 1; order <= k; ++order)
    for (unsigned mask = 1; mask < (1u << k); ++mask) {
      if (static_cast<size_t>(__builtin_popcount(mask)) != order) continue;
      std::string name;
      for (size_t i = 0; i < k; ++i)
        if (mask & (1u << i)) {
          if (!name.empty()) name += ':';
          name += factor_name(i);
        }
      out.push_back(PlannedEffect{"y", name, "all"});
    }
  return out;
}

common::Result<double> analytic_power(const NormalModel& model, const PlannedEffect& effect, double alpha, int n) {
  double df1 = 1;
  for (size_t i : factors_of(effect.effect)) df1 *= model.levels[i] - 1;
  auto r = analysis::power_at(analysis::BetweenDesign{df1, static_cast<size_t>(cells(model))}, model.f, alpha,
                              static_cast<size_t>(n));
  HERITAGE_TRY(r);
  return r->power;
}

common::Result<ReplicateOutcome> run_normal_replicate(const NormalModel& model, int n, std::uint64_t stream_seed,
                                                      const std::vector<PlannedEffect>& effects) {
  const int c = cells(model);
  if (n < 2 * c || n % c != 0)
    return common::bad_input("--participants", std::to_string(n),
                             "must be a multiple of the normal model's " + std::to_string(c) +
                                 " cells with at least 2 per cell");
  participants::Rng rng(stream_seed);
  boost::random::normal_distribution<double> error(0.0, 1.0);
  const auto planned = normal_model_effects(model);
  analysis::Dataset ds;
  ds.source = "normal model";
  ds.dv_name = "y";
  ds.input = analysis::NumericInput::plain_double;
  std::vector<std::vector<std::string>> levels(model.levels.size());
  for (int i = 0; i < n; ++i) {
    // Participant i is in cell i % c; the cell's level of factor j is a mixed-radix digit.
    std::vector<int> level(model.levels.size());
    int rest = i % c;
    for (size_t j = 0; j < model.levels.size(); ++j) {
      level[j] = rest % model.levels[j];
      rest /= model.levels[j];
      levels[j].push_back(std::to_string(level[j] + 1));
    }
    double y = error(rng);
    for (const PlannedEffect& e : planned) {
      double term = model.f;
      for (size_t j : factors_of(e.effect)) term *= contrast(model.levels[j], level[j]);
      y += term;
    }
    ds.dv.push_back(y);
  }
  for (size_t j = 0; j < model.levels.size(); ++j) ds.between.push_back(analysis::make_factor(factor_name(j), levels[j]));
  auto table = analysis::between_anova(ds, analysis::SsType::type3);
  HERITAGE_TRY(table);
  ReplicateOutcome out;
  for (const PlannedEffect& e : effects) out.effects.push_back(effect_outcome(*table, e.effect));
  return out;
}

nlohmann::json to_json(const NormalModel& model) {
  std::string design;
  for (int k : model.levels) {
    if (!design.empty()) design += 'x';
    design += std::to_string(k);
  }
  return {{"f", model.f}, {"design", design}, {"error_sd", 1.0}};
}

}  // namespace heritage::study::power
