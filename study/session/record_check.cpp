#include "study/session/record_check.hpp"

#include <nlohmann/json.hpp>

#include <map>
#include <utility>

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
  auto q = db.prepare("SELECT seq, subject, details_json, at_utc FROM audit_log WHERE action = ?1 ORDER BY seq");
  HERITAGE_TRY(q);
  q->bind(1, action);
  std::map<Key, Audited> out;
  for (;;) {
    auto r = q->step();
    HERITAGE_TRY(r);
    if (!*r) break;
    auto details = Json::parse(q->column_text(2), nullptr, false);
    const std::string task = !details.is_discarded() && details.contains("task") && details["task"].is_string()
                                 ? details["task"].get<std::string>()
                                 : "";
    Audited& a = out[{q->column_text(1), task}];
    if (a.rows++ == 0) {
      a.seq = q->column_int(0);
      a.details = std::move(details);
      a.at_utc = q->column_text(3);
    }
  }
  return out;
}

std::string where(const Key& k) { return k.first + "/" + k.second; }

}  // namespace

Result<SessionRecordVerification> verify_session_records(store::Database& db) {
  SessionRecordVerification v;
  // A schema-v1 study opened read-only (not migrated) has neither table, nor any such audit row.
  auto has = db.prepare("SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name IN ('tlx_presentation', 'practice_skip')");
  HERITAGE_TRY(has);
  auto counted = has->step();
  HERITAGE_TRY(counted);
  if (has->column_int(0) < 2) return v;
  std::optional<std::pair<Key, std::string>> first;  // reported in (code, task) order, TLX before practice
  auto flag = [&](const Key& k, std::string why) {
    if (!first) first.emplace(k, std::move(why));
  };

  // NASA-TLX presentations, rebuilt in the form of their audit rows.
  auto tlx_audit = audited(db, "tlx_presentation");
  HERITAGE_TRY(tlx_audit);
  std::map<Key, Json> stored;
  auto q = db.prepare(
      "SELECT p.code, x.task, x.position, x.pair_index, x.left_item, x.right_item, x.chosen, x.order_seed "
      "FROM tlx_presentation x JOIN session s ON s.id = x.session_id JOIN participant p ON p.id = s.participant_id "
      "ORDER BY p.code, x.task, x.position");
  HERITAGE_TRY(q);
  for (;;) {
    auto r = q->step();
    HERITAGE_TRY(r);
    if (!*r) break;
    const Key k{q->column_text(0), q->column_text(1)};
    Json& j = stored[k];
    if (j.is_null()) j = {{"task", k.second}, {"order_seed", q->column_text(7)}, {"pairs", Json::array()}};
    if (q->column_text(7) != j["order_seed"].get<std::string>()) j["order_seed"] = "(differs between rows)";
    if (q->column_int(2) != static_cast<std::int64_t>(j["pairs"].size()) + 1) j["gap_before_position"] = q->column_int(2);
    j["pairs"].push_back({q->column_int(3), q->column_text(4), q->column_text(5), q->column_text(6)});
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
  auto s = db.prepare(
      "SELECT p.code, k.task, k.at_utc FROM practice_skip k JOIN session s ON s.id = k.session_id "
      "JOIN participant p ON p.id = s.participant_id ORDER BY p.code, k.task");
  HERITAGE_TRY(s);
  for (;;) {
    auto r = s->step();
    HERITAGE_TRY(r);
    if (!*r) break;
    skips[{s->column_text(0), s->column_text(1)}] = s->column_text(2);
  }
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
  auto has_abort = db.prepare("SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = 'task_abort'");
  HERITAGE_TRY(has_abort);
  HERITAGE_TRY(has_abort->step());
  if (has_abort->column_int(0) == 1) {
    auto abort_audit = audited(db, "task_aborted");
    HERITAGE_TRY(abort_audit);
    struct AbortRow {
      std::string reason, at_utc;
      Json trial;  // the aborted trial's id, or null
    };
    std::map<Key, AbortRow> aborts;
    auto a = db.prepare(
        "SELECT p.code, k.task, k.reason, k.at_utc, k.aborted_trial_id FROM task_abort k JOIN session s ON s.id = k.session_id "
        "JOIN participant p ON p.id = s.participant_id ORDER BY p.code, k.task");
    HERITAGE_TRY(a);
    for (;;) {
      auto r = a->step();
      HERITAGE_TRY(r);
      if (!*r) break;
      aborts[{a->column_text(0), a->column_text(1)}] = {a->column_text(2), a->column_text(3),
                                                         a->is_null(4) ? Json(nullptr) : Json(a->column_int(4))};
    }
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
