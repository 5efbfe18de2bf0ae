#include "study/enrollment/enrollment.hpp"

#include <sys/random.h>

#include <nlohmann/json.hpp>

#include <cerrno>

#include "study/enrollment/random_stream.hpp"
#include "study/store/audit.hpp"
#include "study/store/participants.hpp"
#include "study/store/sessions.hpp"

namespace heritage::study {

namespace {

using common::bad_input;
using common::failure;
using store::Database;

std::uint64_t os_random_u64() {
  std::uint64_t v = 0;
  auto* p = reinterpret_cast<unsigned char*>(&v);
  size_t got = 0;
  while (got < sizeof v) {
    const ssize_t n = ::getrandom(p + got, sizeof v - got, 0);
    if (n < 0) {
      CHECK_EQ(errno, EINTR);  // getrandom(0) blocks only until the pool is seeded; other errors are bugs
      continue;
    }
    got += static_cast<size_t>(n);
  }
  return v;
}

common::Status validate_code(const std::string& code) {
  if (code.empty() || code.size() > 64) return bad_input("--participant", "", "a participant code has 1 to 64 characters");
  for (const unsigned char c : code)
    if (c < 0x20 || c == 0x7f) return bad_input("--participant", "", "a participant code has no control characters");
  return {};
}


}  // namespace

CodeSource system_code_source() {
  return [](std::int64_t, int) { return os_random_u64(); };
}

CodeSource seeded_code_source(std::uint64_t seed) {
  return [seed](std::int64_t ordinal, int attempt) {
    return RandomStream::mix(seed, "participant_code/" + std::to_string(ordinal) + "/" + std::to_string(attempt));
  };
}

std::string format_participant_code(std::uint64_t bits) {
  static const char* alphabet = "0123456789ABCDEFGHJKMNPQRSTVWXYZ";
  std::string out = "P-";
  for (int i = 0; i < 8; ++i) {
    if (i == 4) out.push_back('-');
    out.push_back(alphabet[(bits >> (5 * (7 - i))) & 31]);
  }
  return out;
}

common::Result<Enrollment> enroll(Database& db, const Protocol& protocol, const EnrollRequest& request,
                                  const EnrollContext& context) {
  auto stratum = stratum_for(protocol, request.gender, request.age_years);
  HERITAGE_TRY(stratum);
  if (request.code) HERITAGE_TRY(validate_code(*request.code));

  auto tx = store::Transaction::begin(db, /*immediate=*/true);
  HERITAGE_TRY(tx);

  auto count = store::count_participants(db);
  HERITAGE_TRY(count);
  const std::int64_t ordinal = *count;

  auto free_slot = store::first_free_slot(db, *stratum);
  HERITAGE_TRY(free_slot);
  if (!*free_slot)
    return failure(db.path(), "allocation", "the allocation table of stratum '" + *stratum +
                                                "' is exhausted; no participant can be enrolled in it");
  Enrollment e;
  auto allocation = allocation_row(**free_slot);
  HERITAGE_TRY(allocation);
  e.allocation = std::move(*allocation);

  if (request.code) {
    auto taken = store::participant_code_taken(db, *request.code);
    HERITAGE_TRY(taken);
    if (*taken) return bad_input("--participant", "", "code '" + *request.code + "' is already enrolled");
    e.code = *request.code;
  } else {
    const CodeSource codes = context.codes ? context.codes : system_code_source();
    for (int attempt = 0;; ++attempt) {
      CHECK_LT(attempt, 64);  // 40-bit codes: 64 collisions in a row means a broken source
      e.code = format_participant_code(codes(ordinal, attempt));
      auto taken = store::participant_code_taken(db, e.code);
      HERITAGE_TRY(taken);
      if (!*taken) break;
    }
  }

  auto participant = store::insert_participant(
      db, {0, e.code, request.gender, request.age_years, request.simulated, context.at_utc});
  HERITAGE_TRY(participant);
  e.participant_id = *participant;
  HERITAGE_TRY(store::reveal_slot(db, e.allocation.slot, e.participant_id, context.at_utc));
  auto session = store::insert_session(db, e.participant_id, context.at_utc);
  HERITAGE_TRY(session);
  e.session_id = *session;
  HERITAGE_TRY(store::insert_session_transition(db, {e.session_id, "", "created", 0, context.at_utc, "enrolled"}));

  nlohmann::ordered_json enroll_details = {{"gender", std::string(1, request.gender)},
                                           {"age_years", request.age_years ? nlohmann::ordered_json(*request.age_years)
                                                                           : nlohmann::ordered_json(nullptr)},
                                           {"stratum", *stratum},
                                           {"simulated", request.simulated}};
  HERITAGE_TRY(store::append_audit(db, {context.at_utc, context.actor, "enroll", e.code, enroll_details.dump()}));
  nlohmann::ordered_json reveal_details = {
      {"slot", e.allocation.slot},
      {"stratum", e.allocation.stratum},
      {"stratum_position", e.allocation.stratum_position},
      {"arm", nlohmann::ordered_json::parse(arm_json(e.allocation.arm))},
      {"sub_arm", e.allocation.sub_arm ? nlohmann::ordered_json(*e.allocation.sub_arm) : nlohmann::ordered_json(nullptr)},
      {"within_order", e.allocation.within_order}};
  HERITAGE_TRY(store::append_audit(db, {context.at_utc, context.actor, "reveal", e.code, reveal_details.dump()}));
  nlohmann::ordered_json transition = {{"from", ""}, {"to", "created"}, {"step_index", 0}, {"note", "enrolled"}};
  HERITAGE_TRY(store::append_audit(db, {context.at_utc, context.actor, "transition", e.code, transition.dump()}));
  HERITAGE_TRY(tx->commit());
  return e;
}

common::Result<Enrollment> find_enrollment(Database& db, const std::string& code) {
  auto found = store::find_enrolled(db, code);
  HERITAGE_TRY(found);
  if (!*found) return bad_input("--participant", "", "no enrolled participant has the code '" + code + "'");
  Enrollment e;
  e.participant_id = (*found)->participant.id;
  e.session_id = (*found)->session_id;
  e.code = code;
  auto allocation = allocation_row((*found)->allocation);
  HERITAGE_TRY(allocation);
  e.allocation = std::move(*allocation);
  return e;
}

common::Result<std::vector<std::string>> enrolled_codes(Database& db) {
  return store::participant_codes(db);
}

common::Status populate_allocation(Database& db, const Protocol& protocol) {
  auto rows = generate_allocation(protocol);
  HERITAGE_TRY(rows);
  return write_allocation(db, *rows);
}

}  // namespace heritage::study
