// Loads and validates a protocol file. Every error names the file and the
// JSON pointer of the bad field; nothing is written anywhere.
#pragma once

#include <filesystem>
#include <string>

#include "common/result.hpp"
#include "study/protocol/protocol.hpp"

namespace heritage::study {

common::Result<Protocol> load_protocol(const std::filesystem::path& path);

// Parses protocol text; `file` names it in errors and scene paths resolve
// against `base_dir`.
common::Result<Protocol> parse_protocol(const std::string& text, const std::string& file,
                                        const std::filesystem::path& base_dir);

}  // namespace heritage::study
