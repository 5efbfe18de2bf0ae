// Participants (random codes with gender and age only) and the enrolled
// participant as the other modules see it: the participant row, the
// allocation slot revealed to it and its session.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "study/store/allocation_slots.hpp"
#include "study/store/database.hpp"

namespace heritage::study::store {

struct ParticipantRecord {
  std::int64_t id = 0;  // set by insert_participant
  std::string code;
  char gender = 'X';    // F | M | X
  std::optional<int> age_years;
  bool simulated = false;
  std::string enrolled_utc;
};

// The one INSERT of a participant row; returns its id.
Result<std::int64_t> insert_participant(Database& db, const ParticipantRecord& participant);
Result<std::int64_t> count_participants(Database& db);
Result<bool> participant_code_taken(Database& db, const std::string& code);
Result<std::optional<ParticipantRecord>> find_participant(Database& db, const std::string& code);
// Every participant code, in enrollment order.
Result<std::vector<std::string>> participant_codes(Database& db);

struct EnrolledRecord {
  ParticipantRecord participant;
  AllocationSlot allocation;  // the slot revealed to the participant
  std::int64_t session_id = 0;
  std::string session_state;
};

Result<std::optional<EnrolledRecord>> find_enrolled(Database& db, const std::string& code);
// Every enrolled participant, in enrollment order.
Result<std::vector<EnrolledRecord>> enrolled_participants(Database& db);

}  // namespace heritage::study::store
