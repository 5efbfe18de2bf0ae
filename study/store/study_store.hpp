// Creating and opening a study database: the one entry point that applies
// the migrations, records the study and its protocol snapshot, and writes the
// first audit row. `create_study` is atomic at the file level: it builds the
// database under a temporary name and renames it into place only when every
// row is committed, so a failure leaves no file at `path`.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

#include "study/protocol/protocol.hpp"
#include "study/store/database.hpp"

namespace heritage::study::store {

inline constexpr const char* kToolVersion = "heritage 0.1.0";

struct CreateOptions {
  std::string at_utc;  // creation timestamp (system or virtual clock)
  std::string actor = "cli";
  // Extra rows written in the creation transaction (e.g. the allocation
  // sequence); a failure here aborts the whole creation.
  std::function<common::Status(Database&, const Protocol&)> populate = {};
  bool scratch = false;  // a throwaway database (OpenOptions::scratch)
};

common::Status create_study(const std::filesystem::path& path, const Protocol& protocol, const CreateOptions& options);

// Opens an existing study database read-write (or read-only), checks its
// integrity, migrates an older schema and refuses a newer one.
// `scratch`: a throwaway database (OpenOptions::scratch), no integrity check.
common::Result<Database> open_study(const std::filesystem::path& path, bool read_only = false, bool scratch = false);

// The protocol snapshot stored at creation: store/protocol_snapshot.hpp.

}  // namespace heritage::study::store
