#include "study/export/telemetry_export.hpp"


#include <nlohmann/json.hpp>

#include <charconv>
#include <fstream>

#include "common/output_file.hpp"
#include "study/logger/telemetry.hpp"
#include "study/store/recordings.hpp"
#include "study/store/sha256_stream.hpp"

namespace heritage::study {

namespace {

using common::failure;

void put_number(std::string& out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

void put_text(std::string& out, const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) {
    out += s;
    return;
  }
  out += '"';
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
}

constexpr const char* kHeader =
    "participant,task,trial_index,attempt,practice,trial_status,chunk_index,sample_index,t_s,"
    "position_x_m,position_y_m,position_z_m,velocity_x_m_per_s,velocity_y_m_per_s,velocity_z_m_per_s,"
    "force_commanded_x_N,force_commanded_y_N,force_commanded_z_N,force_sent_x_N,force_sent_y_N,force_sent_z_N,"
    "buttons,chunk_dropped_samples,trial_dropped_samples\n";

// Writes to the file and the digest together.
struct Sink {
  std::ofstream file;
  store::Sha256Stream digest;
  std::uint64_t bytes = 0;
  void write(const std::string& s) {
    file.write(s.data(), static_cast<std::streamsize>(s.size()));
    digest.update(s);
    bytes += s.size();
  }
};

}  // namespace

common::Result<TelemetryExportSummary> export_telemetry_csv(store::Database& db, const ExportTarget& o) {
  const std::string file = o.out.string();
  std::error_code ec;
  HERITAGE_TRY(check_export_target(o));
  auto trials = store::telemetry_trials(db);
  HERITAGE_TRY(trials);
  auto stored = store::stored_telemetry_samples(db);
  HERITAGE_TRY(stored);

  const auto tmp = common::temporary_sibling(o.out);
  auto fail = [&](common::Error e) -> common::Error {
    std::filesystem::remove(tmp, ec);
    return e;
  };
  TelemetryExportSummary summary;
  Sink sink;
  sink.file.open(tmp, std::ios::binary | std::ios::trunc);
  if (!sink.file) return fail(failure(file, "", "cannot write the export"));
  sink.write(kHeader);
  std::string buf;
  for (const auto& trial : *trials) {
    std::string prefix;
    put_text(prefix, trial.participant_code);
    prefix += ',';
    put_text(prefix, trial.task);
    prefix += ',' + std::to_string(trial.trial_index) + ',' + std::to_string(trial.attempt) + ',' +
              (trial.practice ? "1" : "0") + ',';
    put_text(prefix, trial.status);
    prefix += ',';
    const std::int64_t trial_dropped = trial.dropped_samples;
    std::int64_t sample_index = 0;
    auto rows = store::for_each_telemetry_chunk(db, trial.trial_id, [&](const store::StoredTelemetryChunk& c) -> common::Status {
      auto records = decode_telemetry(c.format, c.data, c.sample_count);
      HERITAGE_TRY(records);
      const std::string suffix = ',' + std::to_string(c.dropped_count) + ',' + std::to_string(trial_dropped) + '\n';
      buf.clear();
      for (const TelemetrySample& s : records->samples) {
        buf += prefix;
        buf += std::to_string(c.chunk_index) + ',' + std::to_string(sample_index++) + ',';
        put_number(buf, s.t_s);
        for (const auto* v : {&s.position_m, &s.velocity_m_per_s})
          for (int i = 0; i < 3; ++i) {
            buf += ',';
            put_number(buf, (*v)[i]);
          }
        for (int i = 0; i < 3; ++i) {
          buf += ',';
          if (records->has_force_commanded) put_number(buf, s.force_commanded_N[i]);
        }
        for (int i = 0; i < 3; ++i) {
          buf += ',';
          put_number(buf, s.force_sent_N[i]);
        }
        buf += ',' + std::to_string(s.buttons) + suffix;
      }
      sink.write(buf);
      summary.rows += static_cast<std::int64_t>(records->samples.size());
      return {};
    });
    if (!rows.ok()) return fail(rows.error());
    ++summary.trials;
  }
  sink.file.flush();
  if (!sink.file) return fail(failure(file, "", "cannot write the export"));
  sink.file.close();
  if (summary.rows != *stored)
    return fail(failure(file, "rows", std::to_string(summary.rows) + " rows written but the database stores " +
                                          std::to_string(*stored) + " samples"));
  summary.bytes = sink.bytes;
  summary.sha256 = sink.digest.hex_final();

  nlohmann::ordered_json details = {{"format", "telemetry-csv"}, {"file", file}, {"sha256", summary.sha256},
                                    {"bytes", summary.bytes}, {"rows", summary.rows}, {"trials", summary.trials}};
  HERITAGE_TRY(commit_export(db, o, "telemetry-csv", summary.sha256, summary.bytes, std::move(details)));
  return summary;
}

}  // namespace heritage::study
