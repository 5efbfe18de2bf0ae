// Where an export goes, and the one way every export is committed: its data
// file and its provenance file, both named by the user (`--out` and
// `--provenance`), so nothing is written that was not asked for.
//
// The provenance (store/provenance.hpp: build, protocol and plan hashes,
// seed, chain head, session environments) lives in its own JSON file rather
// than in the data file, so a CSV stays readable by read.csv and an export's
// own bytes stay a function of the data alone. The provenance file names the
// data file and its SHA-256; the audit row of the export records both
// files' SHA-256, which `study verify --export` checks.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "common/result.hpp"
#include "study/store/database.hpp"

namespace heritage::study {

struct ExportTarget {
  std::filesystem::path out;             // the data file (--out)
  std::filesystem::path provenance_out;  // its provenance (--provenance)
  std::string at_utc;
  std::string actor;
  bool replace_existing = false;  // an existing file is bad input unless set (--force)
};

// Bad input (exit 2) unless both paths are named, distinct, in existing
// folders, and new or replaceable. Nothing is written.
common::Status check_export_target(const ExportTarget& target);

// The data is already in common::temporary_sibling(target.out). Writes the
// provenance beside it, appends the export's audit row (`details` plus the
// provenance's SHA-256 and the chain head), moves both files into place and
// commits; on any failure both temporaries are removed and nothing appears.
common::Status commit_export(store::Database& db, const ExportTarget& target, std::string_view format,
                             const std::string& sha256, std::uint64_t bytes, nlohmann::ordered_json details);

}  // namespace heritage::study
