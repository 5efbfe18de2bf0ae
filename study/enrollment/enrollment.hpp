// Enrolling a participant: one BEGIN IMMEDIATE transaction takes the lowest
// free allocation slot of the participant's stratum, reveals it, creates the
// participant (a random, non-sequential code with gender and age only: no
// PII), creates the session and appends the audit rows. Two processes
// enrolling into one database serialise on the write lock, so they never take
// the same slot. Timestamps and the code's randomness come from the caller,
// so simulated studies are reproducible row for row.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/result.hpp"
#include "study/enrollment/allocation.hpp"
#include "study/protocol/protocol.hpp"
#include "study/store/database.hpp"
#include "study/store/protocol_snapshot.hpp"

namespace heritage::study {

// Random bits for a participant code: `ordinal` is the number of participants
// already enrolled (read inside the enrollment transaction), `attempt` counts
// retries after a code collision.
using CodeSource = std::function<std::uint64_t(std::int64_t ordinal, int attempt)>;

// Codes from the operating system's CSPRNG (getrandom): for real studies.
CodeSource system_code_source();
// Codes derived from a seed: for simulated studies and tests (deterministic).
CodeSource seeded_code_source(std::uint64_t seed);

// "P-7K3Q-9M2X": 40 random bits in Crockford base32 (no I, L, O, U).
std::string format_participant_code(std::uint64_t bits);

struct EnrollRequest {
  char gender = 'X';                   // F | M | X
  std::optional<int> age_years;        // required when the protocol stratifies by age band
  bool simulated = false;
  std::optional<std::string> code;     // an explicit code (imports); generated when empty
};

struct Enrollment {
  std::int64_t participant_id = 0;
  std::int64_t session_id = 0;
  std::string code;
  AllocationRow allocation;  // the revealed row
};

struct EnrollContext {
  std::string at_utc;
  std::string actor = "cli";
  CodeSource codes;  // system_code_source() when empty
};

common::Result<Enrollment> enroll(store::Database& db, const Protocol& protocol, const EnrollRequest& request,
                                  const EnrollContext& context);

// The revealed allocation of an enrolled participant (bad input when the code is unknown).
common::Result<Enrollment> find_enrollment(store::Database& db, const std::string& code);

// The codes of all enrolled participants, in enrollment order.
common::Result<std::vector<std::string>> enrolled_codes(store::Database& db);

// Generates the allocation sequence inside study creation (the populate hook of store::create_study).
common::Status populate_allocation(store::Database& db, const Protocol& protocol);

// The protocol a study was created with, parsed from its stored snapshot
// (scene paths resolve against the original protocol's folder): the store's.
using store::study_protocol;

}  // namespace heritage::study
