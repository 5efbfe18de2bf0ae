#include "study/dataset/replication.hpp"

#include <cmath>
#include <limits>
#include <set>

#include "analysis/descriptives.hpp"
#include "analysis/report.hpp"
#include "study/dataset/study_analysis.hpp"

namespace heritage::study {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using analysis::json_number;
std::string fmt(double v, const char* f) { return analysis::number_text(v, f); }

}  // namespace

common::Result<std::vector<ReplicationClaim>> read_claims(const nlohmann::json& doc, const std::string& file) {
  if (!doc.is_object() || !doc.contains("replication_claims") || !doc["replication_claims"].is_array())
    return common::bad_input(file, "/replication_claims", "missing: an array of the seed's claims is required");
  std::vector<ReplicationClaim> out;
  const auto& arr = doc["replication_claims"];
  for (size_t i = 0; i < arr.size(); ++i) {
    const auto& j = arr[i];
    const std::string at = "/replication_claims/" + std::to_string(i);
    auto str = [&](const char* key) -> common::Result<std::string> {
      if (!j.contains(key) || !j[key].is_string()) return common::bad_input(file, at + "/" + key, "a string is required");
      return j[key].get<std::string>();
    };
    ReplicationClaim c;
    for (auto [key, dst] : {std::pair{"label", &c.label}, {"measure", &c.measure}, {"task", &c.task}, {"source", &c.source}}) {
      auto v = str(key);
      HERITAGE_TRY(v);
      *dst = std::move(*v);
    }
    if (c.source != "emergent" && c.source.rfind("set:", 0) != 0)
      return common::bad_input(file, at + "/source", "must be 'emergent' or 'set:<parameter>'");
    if (!j.contains("seed") || !j["seed"].is_array() || j["seed"].size() != 2 || !j["seed"][0].is_number() ||
        !j["seed"][1].is_number())
      return common::bad_input(file, at + "/seed", "two numbers are required");
    c.seed_1 = j["seed"][0].get<double>();
    c.seed_2 = j["seed"][1].get<double>();
    if (j.contains("override") && j["override"].is_string()) {
      c.override_name = j["override"].get<std::string>();
    } else {
      auto f = str("factor");
      HERITAGE_TRY(f);
      c.factor = *f;
      if (!j.contains("levels") || !j["levels"].is_array() || j["levels"].size() != 2)
        return common::bad_input(file, at + "/levels", "two levels of the factor are required");
      for (const auto& l : j["levels"]) c.levels.push_back(l.get<std::string>());
    }
    if (j.contains("scale") && j["scale"].is_number()) c.scale = j["scale"].get<double>();
    if (j.contains("seed_significant") && j["seed_significant"].is_boolean()) c.seed_significant = j["seed_significant"].get<bool>();
    if (j.contains("seed_p") && j["seed_p"].is_string()) c.seed_p = j["seed_p"].get<std::string>();
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<ReplicationRow> replicate(const StudyData& data, const std::vector<ReplicationClaim>& claims) {
  std::vector<ReplicationRow> out;
  for (const auto& c : claims) {
    ReplicationRow row;
    row.claim = c;
    std::pair<GroupValues, GroupValues> groups;
    if (!c.override_name.empty()) {
      std::set<std::string> arm;
      for (const auto& r : data.rows)
        if (r.sub_arm == c.override_name) arm.insert(r.between_level);
      groups = two_groups(data, RowFilter{c.measure, c.task}, [&](const StudyRow& r) {
        if (!arm.count(r.between_level)) return -1;
        return r.sub_arm == c.override_name ? 1 : 0;
      });
      row.group_1 = "rest of the arm";
      row.group_2 = c.override_name;
    } else {
      groups = two_groups(data, RowFilter{c.measure, c.task}, [&](const StudyRow& r) {
        return r.between_level == c.levels[0] ? 0 : r.between_level == c.levels[1] ? 1 : -1;
      });
      row.group_1 = c.levels[0];
      row.group_2 = c.levels[1];
    }
    const auto& a = groups.first.summary;
    const auto& b = groups.second.summary;
    row.simulated_1 = a.n ? a.mean * c.scale : kNaN;
    row.simulated_2 = b.n ? b.mean * c.scale : kNaN;
    if (a.n < 2 || b.n < 2) {
      row.p = analysis::PValue{kNaN, analysis::PValue::Kind::undefined};
      row.why = "the study has fewer than 2 participants in a group for " + c.measure + " in " + c.task;
      out.push_back(std::move(row));
      continue;
    }
    const auto t = analysis::welch_t_test(static_cast<double>(a.n), a.mean, a.sd, static_cast<double>(b.n), b.mean, b.sd);
    row.test = "Welch t(" + fmt(t.df, "%.1f") + ") = " + fmt(t.t, "%.2f");
    row.p = t.p;
    const bool undefined = t.p.kind == analysis::PValue::Kind::undefined;
    const double seed_diff = c.seed_1 - c.seed_2, sim_diff = a.mean - b.mean;
    const bool same_direction = (seed_diff > 0) == (sim_diff > 0) && seed_diff != 0 && sim_diff != 0;
    const bool significant = !undefined && t.p.p < 0.05;
    if (undefined) {
      row.why = "no variance in the study's values: no test";
    } else if (!c.seed_significant) {
      row.holds = same_direction;
      row.why = same_direction ? "same direction (the seed states no test)" : "opposite direction";
    } else {
      row.holds = same_direction && significant == *c.seed_significant;
      row.why = std::string(same_direction ? "same direction" : "opposite direction") + ", " +
                (significant ? "significant" : "not significant") + " at .05 where the seed reports " +
                (*c.seed_significant ? "significant" : "not significant");
    }
    out.push_back(std::move(row));
  }
  return out;
}

nlohmann::json to_json(const ReplicationRow& r) {
  nlohmann::json j{{"measure", r.claim.measure},
                   {"task", r.claim.task},
                   {"label", r.claim.label},
                   {"groups", {r.group_1, r.group_2}},
                   {"reported", {json_number(r.claim.seed_1), json_number(r.claim.seed_2)}},
                   {"reported_p", r.claim.seed_p},
                   {"simulated", {json_number(r.simulated_1), json_number(r.simulated_2)}},
                   {"test", r.test},
                   {"p", analysis::to_json(r.p)},
                   {"holds", r.holds ? nlohmann::json(*r.holds) : nlohmann::json(nullptr)},
                   {"why", r.why},
                   {"source", r.claim.source}};
  return j;
}

}  // namespace heritage::study
