// Output files, written the one way Heritage writes every output (exports,
// reports, preregistrations, checkpoints): to a temporary sibling
// (DIR/.NAME.writing-PID), flushed, then renamed over the destination, so a
// reader never sees half a file and a failed write leaves nothing behind.
#pragma once

#include <filesystem>
#include <string_view>

#include "common/result.hpp"

namespace heritage::common {

// DIR/.NAME.writing-PID, beside `out` (the same file system, so the rename
// is atomic).
std::filesystem::path temporary_sibling(const std::filesystem::path& out);

// Bad input (exit 2) when out's folder does not exist, or when `out` exists
// and `replace` is false; `flag` names the option ("--out").
Status check_output_path(const std::filesystem::path& out, bool replace, std::string_view flag);

// Writes `bytes` to `tmp` and flushes it; on failure removes `tmp` and names
// `out` (the file the user asked for) in the error.
Status write_temporary(const std::filesystem::path& tmp, std::string_view bytes, const std::filesystem::path& out);

// Whether two output paths name the same file (after resolving `.`, `..`
// and links of the parts that exist); false when either cannot be resolved.
bool same_output_file(const std::filesystem::path& a, const std::filesystem::path& b);

// check_output_path, then the bytes to temporary_sibling(out), then the
// rename. Nothing is left behind on failure.
Status write_output_file(const std::filesystem::path& out, std::string_view bytes, bool replace,
                         std::string_view flag = "--out");

}  // namespace heritage::common
