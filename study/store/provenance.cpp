#include "study/store/provenance.hpp"

#include <fstream>
#include <iterator>

#include "study/store/audit.hpp"
#include "study/store/build_info.hpp"
#include "study/store/protocol_snapshot.hpp"
#include "study/store/study_record.hpp"

namespace heritage::study::store {

Result<Provenance> read_provenance(Database& db) {
  Provenance p;
  p.heritage_version = heritage_version();
  p.git_commit = heritage_git_commit();
  auto study = read_study(db);
  HERITAGE_TRY(study);
  p.protocol_id = study->protocol_id;
  p.seed = study->seed;
  auto snapshot = read_protocol_snapshot(db);
  HERITAGE_TRY(snapshot);
  p.protocol_sha256 = snapshot->sha256;
  p.analysis_plan_sha256 = analysis_plan_sha256(snapshot->json);
  auto head = chain_head(db);
  HERITAGE_TRY(head);
  p.chain_head = *head;
  auto sessions = session_environments(db);
  HERITAGE_TRY(sessions);
  p.sessions = std::move(*sessions);
  return p;
}

nlohmann::json provenance_json(const Provenance& p) {
  nlohmann::json sessions = nlohmann::json::array();
  for (const auto& s : p.sessions)
    sessions.push_back({{"participant", s.code},
                        {"recorded_utc", s.env.recorded_utc},
                        {"heritage_version", s.env.heritage_version},
                        {"git_commit", s.env.git_commit},
                        {"haptic_device", s.env.haptic_device},
                        {"openhaptics_version", s.env.openhaptics_version},
                        {"xr_runtime", s.env.xr_runtime},
                        {"gl_renderer", s.env.gl_renderer},
                        {"gl_version", s.env.gl_version}});
  return {{"heritage_version", p.heritage_version},
          {"git_commit", p.git_commit},
          {"protocol_id", p.protocol_id},
          {"protocol_sha256", p.protocol_sha256},
          {"analysis_plan_sha256", p.analysis_plan_sha256 ? nlohmann::json(*p.analysis_plan_sha256) : nlohmann::json(nullptr)},
          {"seed", std::to_string(p.seed)},
          {"chain_head", p.chain_head ? nlohmann::json{{"sha256", p.chain_head->hash}, {"rows", p.chain_head->rows}}
                                      : nlohmann::json(nullptr)},
          {"sessions", sessions}};
}

Result<ExportCheck> check_export_file(Database& db, const std::filesystem::path& file) {
  std::ifstream f(file, std::ios::binary);
  if (!f) return common::bad_input(file.string(), "", "cannot read the export");
  const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  ExportCheck check;
  check.sha256 = sha256_hex(bytes);
  auto rows = audit_rows(db, "export");
  HERITAGE_TRY(rows);
  for (const auto& row : *rows) {
    const auto details = nlohmann::json::parse(row.entry.details_json, nullptr, /*allow_exceptions=*/false);
    if (!details.is_object()) continue;
    for (const char* field : {"sha256", "provenance_sha256"})
      if (details.contains(field) && details.at(field) == check.sha256) {
        check.audit_seq = row.seq;
        check.is_sidecar = std::string_view(field) != "sha256";
        check.details_json = row.entry.details_json;
      }
  }
  return check;
}

std::string describe_head(const std::optional<ChainHead>& head) {
  if (!head) return "none (the database predates the row chain)";
  return head->hash + " (" + std::to_string(head->rows) + " rows)";
}

void write_provenance_lines(std::ostream& out, const Provenance& p, std::string_view prefix) {
  out << prefix << "heritage " << p.heritage_version << ", git commit " << p.git_commit << "\n";
  out << prefix << "protocol " << p.protocol_id << ", sha256 " << p.protocol_sha256 << "\n";
  out << prefix << "analysis plan sha256 " << p.analysis_plan_sha256.value_or("none (the protocol declares no analysis plan)") << "\n";
  out << prefix << "seed " << p.seed << "\n";
  out << prefix << "chain head " << describe_head(p.chain_head) << "\n";
  for (const auto& s : p.sessions)
    out << prefix << "session " << s.code << " at " << s.env.recorded_utc << ": heritage " << s.env.heritage_version << " ("
        << s.env.git_commit << "), haptics " << (s.env.haptic_device.empty() ? "none" : s.env.haptic_device)
        << (s.env.openhaptics_version.empty() ? "" : " (OpenHaptics " + s.env.openhaptics_version + ")") << ", OpenXR "
        << (s.env.xr_runtime.empty() ? "none" : s.env.xr_runtime) << ", GL " << s.env.gl_renderer
        << (s.env.gl_version.empty() ? "" : " (" + s.env.gl_version + ")") << "\n";
}

}  // namespace heritage::study::store
