// The study row (one per database): which protocol, its seed, when and by
// which build the study was created.
#pragma once

#include <cstdint>
#include <string>

#include "study/store/database.hpp"

namespace heritage::study::store {

struct StudyRecord {
  std::string protocol_id;
  std::string title;
  std::uint64_t seed = 0;
  std::string created_utc;
  std::string tool_version;
};

Status insert_study(Database& db, const StudyRecord& study);
// Failure when the database has no study row.
Result<StudyRecord> read_study(Database& db);

}  // namespace heritage::study::store
