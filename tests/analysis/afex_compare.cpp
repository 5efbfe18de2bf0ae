#include "tests/analysis/afex_compare.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <set>

namespace heritage::analysis::testing_support {

void Diffs::add(const std::string& kind, const std::string& what, double ours, double reference, double floor) {
  double rel = 0.0;
  if (std::isnan(ours) || std::isnan(reference)) rel = std::isnan(ours) && std::isnan(reference) ? 0.0 : INFINITY;
  else rel = std::fabs(ours - reference) / std::max(std::fabs(reference), floor);
  const auto it = max_rel.find(kind);
  if (it == max_rel.end() || rel > it->second) {
    max_rel[kind] = rel;
    worst[kind] = what;
  }
}

void Diffs::print(const std::string& title) const {
  std::cout << title << ": max relative difference to afex\n";
  for (const auto& [k, v] : max_rel) std::cout << "  " << k << ": " << v << " (" << worst.at(k) << ")\n";
}

namespace {

const Effect* find_effect(const AnovaTable& t, const std::string& name) {
  for (const auto& e : t.effects)
    if (e.name == name) return &e;
  return nullptr;
}

double stratum_ss(const AnovaTable& t, const std::string& name) {
  for (const auto& s : t.strata)
    if (s.name == name) return s.ss;
  ADD_FAILURE() << "no stratum " << name;
  return NAN;
}

// The within part of an effect's name ("phase:hour" of "treatment:phase:hour").
std::string within_term(const AnovaTable& t, const std::string& effect) {
  std::string out, rest = effect + ":";
  for (size_t pos; (pos = rest.find(':')) != std::string::npos; rest.erase(0, pos + 1)) {
    const std::string f = rest.substr(0, pos);
    if (std::find(t.within.begin(), t.within.end(), f) != t.within.end()) out += (out.empty() ? "" : ":") + f;
  }
  return out;
}

}  // namespace

void compare_with_afex(const AnovaTable& ours, const nlohmann::json& ref, const std::string& label, Diffs& d) {
  std::set<std::string> excluded, ref_excluded;
  for (const auto& x : ours.excluded) excluded.insert(x.subject);
  for (const auto& x : ref["excluded"]) ref_excluded.insert(x.get<std::string>());
  EXPECT_EQ(excluded, ref_excluded) << label;
  ASSERT_EQ(ours.effects.size(), ref["effects"].size()) << label;
  for (size_t i = 0; i < ours.effects.size(); ++i) {
    const auto& r = ref["effects"][i];
    const std::string name = r["effect"].get<std::string>();
    const std::string what = label + " " + name;
    EXPECT_EQ(ours.effects[i].name, name) << label << ": afex's order";
    const Effect* e = find_effect(ours, name);
    if (!e) {
      ADD_FAILURE() << what << " missing";
      continue;
    }
    EXPECT_EQ(e->df1, r["df1"].get<double>()) << what;
    EXPECT_EQ(e->df2, r["df2"].get<double>()) << what;
    // SS against the size of its stratum; F, eta^2 absolute below 1e-12.
    const double ss_floor = 1e-12 * (std::fabs(r["ss"].get<double>()) + std::fabs(r["error_ss"].get<double>()));
    d.add("SS", what, e->ss, r["ss"].get<double>(), ss_floor);
    d.add("error SS", what, stratum_ss(ours, e->error_term), r["error_ss"].get<double>(), ss_floor);
    d.add("F", what, e->F, r["F"].get<double>(), 1e-12);
    d.add("p", what, e->p.p, r["p"].get<double>());
    d.add("partial eta^2", what, e->partial_eta_sq, r["pes"].get<double>(), 1e-12);
    d.add("ges", what, e->ges, r["ges"].get<double>(), 1e-12);
    EXPECT_EQ(e->greenhouse_geisser.has_value(), r.contains("gg_eps")) << what;
    if (!e->greenhouse_geisser || !r.contains("gg_eps")) continue;
    d.add("epsilon", what + " GG", e->greenhouse_geisser->epsilon, r["gg_eps"].get<double>());
    d.add("epsilon", what + " HF", e->huynh_feldt->epsilon, r["hf_eps"].get<double>());
    d.add("epsilon", what + " HF uncapped", e->huynh_feldt->epsilon_uncapped, r["hf_eps_uncapped"].get<double>());
    d.add("p", what + " GG", e->greenhouse_geisser->p.p, r["gg_p"].get<double>());
    d.add("p", what + " HF", e->huynh_feldt->p.p, r["hf_p"].get<double>());
  }
  for (const auto& s : ref["sphericity"]) {
    const std::string term = within_term(ours, s["effect"].get<std::string>());
    const auto it = std::find_if(ours.sphericity.begin(), ours.sphericity.end(),
                                 [&](const Mauchly& m) { return m.effect == term; });
    if (it == ours.sphericity.end()) {
      ADD_FAILURE() << label << ": no Mauchly test for " << term;
      continue;
    }
    d.add("Mauchly W", label + " " + term, it->W, s["W"].get<double>());
    d.add("p", label + " Mauchly " + term, it->p.p, s["p"].get<double>());
  }
}

}  // namespace heritage::analysis::testing_support
