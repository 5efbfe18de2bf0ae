// The telemetry export (`heritage study export --format telemetry-csv`): one
// long-form CSV file with one row per stored telemetry sample, every trial
// that has telemetry (practice, interrupted and aborted attempts included,
// and named by their columns), so its row count is the stored sample count.
// Columns (data_schema/telemetry.md): participant, task, trial_index,
// attempt, practice, trial_status, chunk_index, sample_index, t_s,
// position_{x,y,z}_m, velocity_{x,y,z}_m_per_s, force_commanded_{x,y,z}_N
// (empty for samples of v1 chunks, which did not store it),
// force_sent_{x,y,z}_N, buttons, chunk_dropped_samples (lost before this
// sample's chunk), trial_dropped_samples (lost in the whole trial).
// Streamed to a temporary file, then committed with its provenance file and
// audit row as every export is (export_target.hpp).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "common/result.hpp"
#include "study/export/export_target.hpp"
#include "study/store/database.hpp"

namespace heritage::study {

struct TelemetryExportSummary {
  std::int64_t rows = 0;     // samples written (= the stored sample count)
  std::int64_t trials = 0;   // trials with telemetry
  std::uint64_t bytes = 0;
  std::string sha256;
};

common::Result<TelemetryExportSummary> export_telemetry_csv(store::Database& db, const ExportTarget& target);

}  // namespace heritage::study
