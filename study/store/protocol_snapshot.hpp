// The protocol snapshot: the exact protocol JSON a study was created with,
// stored once at `study init`. This module is the one place that reads it
// and the one place that parses it, in two depths:
//   read_snapshot_design  the design names the exports, `study status` and
//                         the analysis dataset need (tolerant: it needs no
//                         scene file, so a study moved away from its
//                         protocol's folder still exports and analyses);
//   study_protocol        the full, validated Protocol that enrollment and
//                         sessions run (scene paths resolve against the
//                         original protocol's folder).
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "study/protocol/protocol.hpp"
#include "study/store/database.hpp"

namespace heritage::study::store {

struct ProtocolSnapshot {
  std::string sha256;       // of json
  std::string source_path;  // the protocol file it was loaded from
  std::string json;         // the exact bytes
  std::string loaded_utc;
};

// The one INSERT of a snapshot row (study creation); a protocol with an
// analysis plan gets its seal row in the same transaction (below).
Status insert_protocol_snapshot(Database& db, const ProtocolSnapshot& snapshot);
// The study's snapshot (the first row); bad input when there is none.
Result<ProtocolSnapshot> read_protocol_snapshot(Database& db);

struct SnapshotTask {
  std::string id, within_level;
  int trials = 1;
};
struct SnapshotOverride {
  std::string name;
  std::string shader;  // "" when the override sets none
  std::vector<std::string> tasks;
};
struct SnapshotDesign {
  ProtocolSnapshot snapshot;
  std::string protocol_id;
  int target_n = 0;
  std::vector<std::pair<std::string, std::vector<std::string>>> between;  // factor -> declared levels
  std::optional<std::string> within_factor;                                // design.within[0]
  std::vector<std::string> within_levels;                                  // its declared levels
  std::vector<SnapshotTask> tasks;                                         // protocol order
  std::vector<SnapshotOverride> overrides;
};
// A failure naming protocol_snapshot when the stored JSON lacks a name these need.
Result<SnapshotDesign> read_snapshot_design(Database& db);

Result<Protocol> study_protocol(Database& db);

// The analysis plan's seal (table analysis_plan_seal, schema version 5): the
// SHA-256 of the plan's canonical text (study/protocol/analysis_plan.hpp),
// stored with the snapshot at `study init` and chained with it.
//
// The one owner of that hash: of the "analysis_plan" of a protocol's JSON
// text; empty when the protocol declares none (or the text is not JSON).
std::optional<std::string> analysis_plan_sha256(const std::string& protocol_json);

struct PlanSeal {
  std::optional<std::string> plan_sha256;    // of the snapshot's plan as stored now; empty: it declares none
  std::optional<std::string> sealed_sha256;  // the seal row's; empty: no seal row
  std::string sealed_utc;
  bool seal_table = true;                    // false: the schema predates the seal
  std::optional<std::string> problem;        // the seal and the snapshot disagree: names table, key and column
  bool ok() const { return !problem.has_value(); }
};
// Reads the study's seal and checks it against its (first) snapshot; a
// missing snapshot or seal row is a problem, not an error.
Result<PlanSeal> read_plan_seal(Database& db);

// Seals the plan of every snapshot that has one and no seal yet (the
// migration that introduces the seal). Returns how many it sealed.
Result<int> seal_existing_plans(Database& db, const std::string& at_utc);

}  // namespace heritage::study::store
