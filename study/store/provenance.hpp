// The provenance every output carries (exports, analysis JSON, reports, R
// scripts): which build of Heritage wrote it, from which protocol and
// analysis plan, the study's seed, the row chain's head at the time (the
// state of the data it was made from), and per session the device and driver
// versions in use. One reader and two renderings, so every output says the
// same thing the same way.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/store/database.hpp"
#include "study/store/row_chain.hpp"
#include "study/store/session_environment.hpp"

namespace heritage::study::store {

struct Provenance {
  std::string heritage_version;
  std::string git_commit;
  std::string protocol_id;
  std::string protocol_sha256;                      // of the protocol file's exact bytes
  std::optional<std::string> analysis_plan_sha256;  // of the protocol's analysis_plan (compact JSON); empty when it has none
  std::uint64_t seed = 0;
  std::optional<ChainHead> chain_head;              // empty for a database from before the row chain
  std::vector<SessionEnvironmentRow> sessions;
};

Result<Provenance> read_provenance(Database& db);

// {"heritage_version", "git_commit", "protocol_id", "protocol_sha256",
//  "analysis_plan_sha256" (null when none), "seed" (decimal text: a uint64),
//  "chain_head": {"sha256", "rows"} (null when none), "sessions": [...]}
nlohmann::json provenance_json(const Provenance& p);

// The same as lines of text, each starting with `prefix` (e.g. "# " in an R
// script or a CSV sidecar).
void write_provenance_lines(std::ostream& out, const Provenance& p, std::string_view prefix);

// Whether `file` is an export this database wrote (or its provenance
// sidecar): its SHA-256 must be the one an `export` audit row of the
// (verified) audit log recorded. An edited byte gives another hash.
struct ExportCheck {
  std::string sha256;                 // of the file as it is now
  std::optional<std::int64_t> audit_seq;  // the export's audit row; empty when no row names this hash
  bool is_sidecar = false;            // the file is an export's provenance file
  std::string details_json;           // that audit row's details
};
Result<ExportCheck> check_export_file(Database& db, const std::filesystem::path& file);

// "HASH (N rows)" or "none (the database predates the row chain)".
std::string describe_head(const std::optional<ChainHead>& head);

}  // namespace heritage::study::store
