#include "study/store/protocol_snapshot.hpp"

#include "study/store/row_chain.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>

#include "study/protocol/loader.hpp"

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

}  // namespace

Status insert_protocol_snapshot(Database& db, const ProtocolSnapshot& s) {
  auto ins = db.prepare("INSERT INTO protocol_snapshot (sha256, source_path, json, loaded_utc) VALUES (?1, ?2, ?3, ?4)");
  HERITAGE_TRY(ins);
  ins->bind(1, s.sha256).bind(2, s.source_path).bind(3, s.json).bind(4, s.loaded_utc);
  HERITAGE_TRY(ins->run());
  return chain_row(db, "protocol_snapshot", {db.last_insert_rowid()});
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
