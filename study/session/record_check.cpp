#include "study/session/record_check.hpp"

#include <nlohmann/json.hpp>

#include <map>
#include <utility>

#include "study/store/audit.hpp"
#include "study/store/migrations.hpp"
#include "study/store/questionnaires.hpp"
#include "study/store/sessions.hpp"

namespace heritage::study {

namespace {

using common::Result;
using Json = nlohmann::ordered_json;
using Key = std::pair<std::string, std::string>;  // participant code, task

struct Audited {
  std::int64_t seq = 0;
  int rows = 0;
  Json details;
  std::string at_utc;
};

// The audit rows of one action, by (subject, details.task).
Result<std::map<Key, Audited>> audited(store::Database& db, const char* action) {
  auto rows = store::audit_rows(db, action);
  HERITAGE_TRY(rows);
  std::map<Key, Audited> out;
  for (const auto& row : *rows) {
    auto details = Json::parse(row.entry.details_json, nullptr, false);
    const std::string task = !details.is_discarded() && details.contains("task") && details["task"].is_string()
                                 ? details["task"].get<std::string>()
                                 : "";
    Audited& a = out[{row.entry.subject, task}];
    if (a.rows++ == 0) {
      a.seq = row.seq;
      a.details = std::move(details);
      a.at_utc = row.entry.at_utc;
    }
  }
  return out;
}

std::string where(const Key& k) { return k.first + "/" + k.second; }

}  // namespace

Result<SessionRecordVerification> verify_session_records(store::Database& db) {
  SessionRecordVerification v;
  // A schema-v1 study opened read-only (not migrated) has neither table, nor any such audit row.
  auto has_tlx = store::has_table(db, "tlx_presentation");
  HERITAGE_TRY(has_tlx);
  auto has_skip = store::has_table(db, "practice_skip");
  HERITAGE_TRY(has_skip);
  if (!*has_tlx || !*has_skip) return v;
  std::optional<std::pair<Key, std::string>> first;  // reported in (code, task) order, TLX before practice
  auto flag = [&](const Key& k, std::string why) {
    if (!first) first.emplace(k, std::move(why));
  };

  // NASA-TLX presentations, rebuilt in the form of their audit rows.
  auto tlx_audit = audited(db, "tlx_presentation");
  HERITAGE_TRY(tlx_audit);
  std::map<Key, Json> stored;
  auto presentations = store::all_tlx_presentations(db);
  HERITAGE_TRY(presentations);
  for (const auto& x : *presentations) {
    const Key k{x.code, x.task};
    Json& j = stored[k];
    if (j.is_null()) j = {{"task", k.second}, {"order_seed", x.order_seed}, {"pairs", Json::array()}};
    if (x.order_seed != j["order_seed"].get<std::string>()) j["order_seed"] = "(differs between rows)";
    if (x.position != static_cast<std::int64_t>(j["pairs"].size()) + 1) j["gap_before_position"] = x.position;
    j["pairs"].push_back({x.pair_index, x.left_item, x.right_item, x.chosen});
  }
  for (const auto& [k, j] : stored) {
    ++v.tlx_presentations;
    const auto a = tlx_audit->find(k);
    if (a == tlx_audit->end()) flag(k, "the NASA-TLX presentation of " + where(k) + " has no audit row");
    else if (a->second.rows > 1) flag(k, "the NASA-TLX presentation of " + where(k) + " is audited more than once");
    else if (j["pairs"].size() != 15) flag(k, "the NASA-TLX presentation of " + where(k) + " has " + std::to_string(j["pairs"].size()) + " of its 15 comparisons");
    else if (j != a->second.details)
      flag(k, "the NASA-TLX presentation of " + where(k) + " differs from its audit row (seq " + std::to_string(a->second.seq) + ")");
  }
  for (const auto& [k, a] : *tlx_audit)
    if (!stored.count(k))
      flag(k, "the NASA-TLX presentation of " + where(k) + " is audited (seq " + std::to_string(a.seq) + ") but its rows are gone");

  // Declined practice trials.
  auto skip_audit = audited(db, "practice_skipped");
  HERITAGE_TRY(skip_audit);
  std::map<Key, std::string> skips;  // -> at_utc
  auto skip_rows = store::practice_skips(db);
  HERITAGE_TRY(skip_rows);
  for (const auto& k : *skip_rows) skips[{k.code, k.task}] = k.at_utc;
  for (const auto& [k, at_utc] : skips) {
    ++v.practice_skips;
    const auto a = skip_audit->find(k);
    if (a == skip_audit->end()) {
      flag(k, "the declined practice of " + where(k) + " has no audit row");
      continue;
    }
    const std::string& audited_at = a->second.at_utc;
    if (a->second.rows > 1) flag(k, "the declined practice of " + where(k) + " is audited more than once");
    else if (audited_at != at_utc)
      flag(k, "the declined practice of " + where(k) + " differs from its audit row (seq " + std::to_string(a->second.seq) + ")");
  }
  for (const auto& [k, a] : *skip_audit)
    if (!skips.count(k))
      flag(k, "the declined practice of " + where(k) + " is audited (seq " + std::to_string(a.seq) + ") but its row is gone");

  // Aborted tasks (schema v3; a v2 study opened read-only has no such table).
  auto has_abort = store::has_table(db, "task_abort");
  HERITAGE_TRY(has_abort);
  if (*has_abort) {
    auto abort_audit = audited(db, "task_aborted");
    HERITAGE_TRY(abort_audit);
    struct AbortRow {
      std::string reason, at_utc;
      Json trial;  // the aborted trial's id, or null
    };
    std::map<Key, AbortRow> aborts;
    auto abort_rows = store::task_aborts(db);
    HERITAGE_TRY(abort_rows);
    for (const auto& a : *abort_rows)
      aborts[{a.code, a.task}] = {a.reason, a.at_utc, a.aborted_trial_id ? Json(*a.aborted_trial_id) : Json(nullptr)};
    for (const auto& [k, row] : aborts) {
      ++v.task_aborts;
      const auto au = abort_audit->find(k);
      if (au == abort_audit->end()) {
        flag(k, "the aborted task " + where(k) + " has no audit row");
        continue;
      }
      const std::string& audited_at = au->second.at_utc;
      const Json& d = au->second.details;
      const Json audited_trial =
          d.contains("aborted_trial") && d["aborted_trial"].is_object() && d["aborted_trial"].contains("trial_id")
              ? d["aborted_trial"]["trial_id"]
              : Json(nullptr);
      if (au->second.rows > 1) flag(k, "the aborted task " + where(k) + " is audited more than once");
      else if (audited_at != row.at_utc || !d.contains("reason") || d["reason"] != row.reason || audited_trial != row.trial)
        flag(k, "the aborted task " + where(k) + " differs from its audit row (seq " + std::to_string(au->second.seq) + ")");
    }
    for (const auto& [k, au] : *abort_audit)
      if (!aborts.count(k))
        flag(k, "the aborted task " + where(k) + " is audited (seq " + std::to_string(au.seq) + ") but its row is gone");
  }

  if (first) v.problem = first->second;
  return v;
}

}  // namespace heritage::study
