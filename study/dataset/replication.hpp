// The seed's reported claims side by side with a simulated (or real) study:
// one row per claim of protocols/reported/paper-replication.json's
// "replication_claims" (schema: data_schema/reported-summaries.schema.json),
// with the seed's values, the study's values, the study's test and p, and
// whether the claim holds: the same direction and, where the seed states
// one, the same significance at alpha = .05. Each claim carries where the
// simulated effect comes from: "emergent" (the engine, device, motor and
// perception model) or "set:<parameter>" (a response-model parameter fixes
// it, so agreement reproduces an assumption, not a finding).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analysis/distributions.hpp"
#include "common/result.hpp"
#include "study/dataset/study_dataset.hpp"

namespace heritage::study {

struct ReplicationClaim {
  std::string label;                 // e.g. "TCT, embroidery (Table 1)"
  std::string measure, task;
  std::string factor;                // arm claims: the between factor and its two levels
  std::vector<std::string> levels;
  std::string override_name;         // override claims: the rest of the arm vs the sub-arm
  double seed_1 = 0.0, seed_2 = 0.0; // the seed's values, on the seed's scale
  double scale = 1.0;                // study value x scale = the seed's scale (TLX 0-100 -> 0-10: 0.1)
  std::optional<bool> seed_significant;
  std::string seed_p;                // as reported, e.g. "p < .001"
  std::string source;                // emergent | set:<parameter>
};

// Bad input naming the file and JSON pointer for a malformed claim.
common::Result<std::vector<ReplicationClaim>> read_claims(const nlohmann::json& doc, const std::string& file);

struct ReplicationRow {
  ReplicationClaim claim;
  std::string group_1, group_2;
  double simulated_1 = 0.0, simulated_2 = 0.0;  // NaN when the study has no such data
  std::string test;                              // "Welch t(df) = t"
  analysis::PValue p;
  std::optional<bool> holds;                     // nullopt when the study cannot test it
  std::string why;                               // one line
};

std::vector<ReplicationRow> replicate(const StudyData& data, const std::vector<ReplicationClaim>& claims);

nlohmann::json to_json(const ReplicationRow& row);

}  // namespace heritage::study
