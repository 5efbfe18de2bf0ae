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

// The one INSERT of a snapshot row (study creation).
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

}  // namespace heritage::study::store
