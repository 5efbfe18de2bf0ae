#include "study/store/protocol_snapshot.hpp"

#include "study/store/row_chain.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>

#include "study/protocol/analysis_plan.hpp"
#include "study/protocol/loader.hpp"
#include "study/store/audit.hpp"
#include "study/store/migrations.hpp"

namespace heritage::study::store {

namespace {

using Json = nlohmann::json;

// Level names: strings, or objects naming their level by "id" or "name".
std::vector<std::string> level_names(const Json& levels) {
  std::vector<std::string> out;
  if (!levels.is_array()) return out;
  for (const auto& l : levels) {
    if (l.is_string()) out.push_back(l.get<std::string>());
    else if (l.is_object() && l.contains("id") && l["id"].is_string()) out.push_back(l["id"].get<std::string>());
    else if (l.is_object() && l.contains("name") && l["name"].is_string()) out.push_back(l["name"].get<std::string>());
  }
  return out;
}

// The one INSERT of a seal row, chained.
Status insert_plan_seal(Database& db, std::int64_t snapshot_id, const std::string& sha256, const std::string& at_utc) {
  auto ins = db.prepare("INSERT INTO analysis_plan_seal (snapshot_id, sha256, sealed_utc) VALUES (?1, ?2, ?3)");
  HERITAGE_TRY(ins);
  ins->bind(1, snapshot_id).bind(2, sha256).bind(3, at_utc);
  HERITAGE_TRY(ins->run());
  return chain_row(db, "analysis_plan_seal", {snapshot_id});
}

}  // namespace

Status insert_protocol_snapshot(Database& db, const ProtocolSnapshot& s) {
  auto ins = db.prepare("INSERT INTO protocol_snapshot (sha256, source_path, json, loaded_utc) VALUES (?1, ?2, ?3, ?4)");
  HERITAGE_TRY(ins);
  ins->bind(1, s.sha256).bind(2, s.source_path).bind(3, s.json).bind(4, s.loaded_utc);
  HERITAGE_TRY(ins->run());
  const std::int64_t id = db.last_insert_rowid();
  HERITAGE_TRY(chain_row(db, "protocol_snapshot", {id}));
  if (const auto plan = analysis_plan_sha256(s.json)) return insert_plan_seal(db, id, *plan, s.loaded_utc);
  return {};
}

std::optional<std::string> analysis_plan_sha256(const std::string& protocol_json) {
  const auto protocol = Json::parse(protocol_json, nullptr, /*allow_exceptions=*/false);
  if (!protocol.is_object() || !protocol.contains("analysis_plan")) return std::nullopt;
  return sha256_hex(plan_canonical_json(protocol.at("analysis_plan")));
}

Result<PlanSeal> read_plan_seal(Database& db) {
  PlanSeal seal;
  std::optional<std::int64_t> snapshot_id, sealed_id;
  {
    auto q = db.prepare("SELECT id, json FROM protocol_snapshot ORDER BY id LIMIT 1");
    HERITAGE_TRY(q);
    HERITAGE_TRY(read_one_row(*q, [&](Statement& r) {
      snapshot_id = r.column_int(0);
      seal.plan_sha256 = analysis_plan_sha256(r.column_text(1));
    }));
  }
  auto has = has_table(db, "analysis_plan_seal");
  HERITAGE_TRY(has);
  seal.seal_table = *has;
  if (!*has) return seal;
  auto q = db.prepare("SELECT snapshot_id, sha256, sealed_utc FROM analysis_plan_seal ORDER BY snapshot_id LIMIT 1");
  HERITAGE_TRY(q);
  HERITAGE_TRY(read_one_row(*q, [&](Statement& r) {
    sealed_id = r.column_int(0);
    seal.sealed_sha256 = r.column_text(1);
    seal.sealed_utc = r.column_text(2);
  }));
  if (seal.plan_sha256 && !sealed_id)
    seal.problem = "table analysis_plan_seal, key snapshot_id=" + std::to_string(*snapshot_id) +
                   ": missing (the snapshot declares an analysis plan that has no seal)";
  else if (sealed_id && (!snapshot_id || *sealed_id != *snapshot_id))
    seal.problem = "table analysis_plan_seal, key snapshot_id=" + std::to_string(*sealed_id) +
                   ": seals a protocol snapshot the database does not have first";
  else if (sealed_id && !seal.plan_sha256)
    seal.problem = "table protocol_snapshot, key id=" + std::to_string(*snapshot_id) +
                   ", column json: has no analysis_plan, but analysis_plan_seal seals one (" + *seal.sealed_sha256 + ")";
  else if (sealed_id && *seal.plan_sha256 != *seal.sealed_sha256)
    seal.problem = "table analysis_plan_seal, key snapshot_id=" + std::to_string(*sealed_id) + ", column sha256: sealed " +
                   *seal.sealed_sha256 + ", but the analysis_plan in protocol_snapshot.json hashes to " + *seal.plan_sha256 +
                   " (the plan or its seal was changed after study init)";
  return seal;
}

Result<int> seal_existing_plans(Database& db, const std::string& at_utc) {
  std::vector<std::pair<std::int64_t, std::string>> unsealed;
  auto q = db.prepare(
      "SELECT id, json FROM protocol_snapshot WHERE id NOT IN (SELECT snapshot_id FROM analysis_plan_seal) ORDER BY id");
  HERITAGE_TRY(q);
  HERITAGE_TRY(for_each_row(*q, [&](Statement& r) {
    if (auto plan = analysis_plan_sha256(r.column_text(1))) unsealed.emplace_back(r.column_int(0), *plan);
  }));
  for (const auto& [id, sha] : unsealed) HERITAGE_TRY(insert_plan_seal(db, id, sha, at_utc));
  return static_cast<int>(unsealed.size());
}


Result<ProtocolSnapshot> read_protocol_snapshot(Database& db) {
  auto q = db.prepare("SELECT sha256, source_path, json, loaded_utc FROM protocol_snapshot ORDER BY id LIMIT 1");
  HERITAGE_TRY(q);
  ProtocolSnapshot s;
  auto found = read_one_row(*q, [&](Statement& r) { s = {r.column_text(0), r.column_text(1), r.column_text(2), r.column_text(3)}; });
  HERITAGE_TRY(found);
  if (!*found) return common::bad_input(db.path(), "protocol_snapshot", "has no protocol snapshot");
  return s;
}

Result<SnapshotDesign> read_snapshot_design(Database& db) {
  auto snapshot = read_protocol_snapshot(db);
  HERITAGE_TRY(snapshot);
  SnapshotDesign d;
  d.snapshot = std::move(*snapshot);
  const Json j = Json::parse(d.snapshot.json, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return common::failure(db.path(), "protocol_snapshot", "is not valid JSON");
  // The snapshot passed the loader at init; read only the names the readers need.
  try {
    d.protocol_id = j.value("id", std::string());
    const Json& design = j.at("design");
    d.target_n = design.value("target_n", 0);
    for (const auto& f : design.at("between")) d.between.emplace_back(f.at("name").get<std::string>(), level_names(f.at("levels")));
    if (design.contains("within") && !design.at("within").empty()) {
      d.within_factor = design.at("within")[0].at("name").get<std::string>();
      if (design.at("within")[0].contains("levels")) d.within_levels = level_names(design.at("within")[0].at("levels"));
    }
    if (j.contains("tasks"))
      for (const auto& t : j.at("tasks"))
        d.tasks.push_back({t.at("id").get<std::string>(), t.at("within_level").get<std::string>(), t.value("trials", 1)});
    if (design.contains("overrides"))
      for (const auto& o : design.at("overrides"))
        d.overrides.push_back({o.at("name").get<std::string>(), o.at("set").value("shader", std::string()),
                               o.at("tasks").get<std::vector<std::string>>()});
  } catch (const Json::exception& e) {
    return common::failure(db.path(), "protocol_snapshot", std::string("is not a protocol this build can read: ") + e.what());
  }
  return d;
}

Result<Protocol> study_protocol(Database& db) {
  auto snapshot = read_protocol_snapshot(db);
  HERITAGE_TRY(snapshot);
  const std::filesystem::path source = snapshot->source_path;
  auto p = parse_protocol(snapshot->json, db.path() + " (protocol snapshot of " + source.string() + ")", source.parent_path());
  if (p.ok()) p->source_path = source;
  return p;
}

}  // namespace heritage::study::store
