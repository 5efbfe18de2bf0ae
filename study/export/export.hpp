// Study exports: long CSV (one row per participant x task x counted trial,
// with every metric and the questionnaire scores), wide CSV (one row per
// participant), JSON (the whole participant record), and SPSS .sav through
// Debian's ReadStat with variable and value labels. Only revealed
// allocations appear (the sealed rest of the sequence never leaves the
// database); practice trials and interrupted attempts are left out, so a
// study resumed after a crash exports the same bytes as one that never
// crashed. An export is two files the user names, the data and its
// provenance (export_target.hpp), and an audit row with both SHA-256s;
// `study verify --export` checks either file.
//
// Corrections (study/session/correction.hpp): every export shows a cell's
// latest corrected value, and says so. The CSV and SAV tables end with a
// `corrected` column naming (separated by ';') the columns of that row whose
// values come from a correction; JSON lists each participant's corrections in
// full (original, new value, reason, time). The originals stay in the database
// untouched. A corrected gender or age does not move the participant to
// another stratum: `stratum` is the one the allocation used.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <variant>
#include <vector>

#include "common/result.hpp"
#include "study/enrollment/allocation.hpp"
#include "study/export/export_target.hpp"
#include "study/session/correction.hpp"
#include "study/store/database.hpp"

namespace heritage::study {

enum class ExportFormat { csv, csv_wide, json, sav };
common::Result<ExportFormat> parse_export_format(const std::string& text);
std::string_view to_string(ExportFormat format);

struct ExportTrial {
  int trial_index = 0;
  std::string started_utc, ended_utc;
  std::map<std::string, std::pair<double, std::string>> metrics;  // name -> (value, unit), corrected
  std::set<std::string> corrected;                                // metric names whose value is a correction
};

// One of the 15 NASA-TLX comparisons as shown (table tlx_presentation).
struct ExportTlxComparison {
  int position = 0;  // 1..15, the order shown
  int pair_index = 0;
  std::string left, right, chosen;
};

struct ExportTask {
  std::string task_id, within_level;
  int position = 0;
  std::optional<std::string> shader_override;
  std::vector<ExportTrial> trials;        // completed, counted trials
  std::map<std::string, double> nasa_tlx; // item -> value, as stored
  std::optional<double> realism;
  std::set<std::string> corrected;        // questionnaire items whose value is a correction
  std::string tlx_order_seed;             // with tlx_presentation (JSON export only)
  std::vector<ExportTlxComparison> tlx_presentation;  // empty when none was stored
};

struct ExportParticipant {
  std::string code;
  char gender = 'X';
  std::optional<int> age_years;
  bool simulated = false;
  std::string enrolled_utc;
  AllocationRow allocation;
  std::string session_state;
  std::optional<std::string> withdrawal_reason;
  bool analysable = false;  // complete and not withdrawn
  std::vector<ExportTask> tasks;  // the participant's order
  std::set<std::string> corrected;           // gender | age_years when corrected
  std::vector<CorrectionRecord> corrections;  // every correction of this participant's rows, in order
};

struct ExportData {
  std::string protocol_id, title, created_utc, tool_version, protocol_sha256;
  std::uint64_t seed = 0;
  std::vector<std::pair<std::string, std::vector<std::string>>> between;  // factor -> levels
  std::string within_factor = "within_level";
  std::vector<std::string> within_levels;
  std::vector<std::string> task_ids;                  // protocol order
  std::map<std::string, int> task_trials;             // counted trials per task
  std::map<std::string, std::string> metric_units;    // every metric seen
  std::vector<std::string> sub_arms;
  std::vector<ExportParticipant> participants;        // enrollment order
  int corrected_cells = 0;                            // cells whose exported value is a correction
};

common::Result<ExportData> load_export_data(store::Database& db);

// A table for CSV and SAV: categorical text columns carry their categories,
// coded 1..n with value labels in SAV.
struct ExportColumn {
  std::string name;
  std::string label;
  enum class Type { number, text, category } type = Type::number;
  std::vector<std::string> categories;
};
using ExportCell = std::variant<std::monostate, double, std::string>;
struct ExportTable {
  std::vector<ExportColumn> columns;
  std::vector<std::vector<ExportCell>> rows;
};

ExportTable long_table(const ExportData& data);
ExportTable wide_table(const ExportData& data);
std::string to_csv(const ExportTable& table);
std::string to_json(const ExportData& data);
common::Result<std::string> to_sav(const ExportTable& table, const std::string& file_label);

// Renders `format`, then writes it and its provenance (export_target.hpp)
// with the audit row. Returns the data bytes written. A missing or existing
// file (without target.replace_existing) is bad input, and nothing is written.
common::Result<std::string> export_study(store::Database& db, ExportFormat format, const ExportTarget& target);

}  // namespace heritage::study
