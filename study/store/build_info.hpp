// Which build of Heritage this is: its version and the git commit it was
// built from, fixed when CMake configured the build tree (build_info.cpp.in).
// Outside a git checkout the commit is "unknown". The commit is the one
// checked out at configure time; reconfigure after a commit to refresh it.
#pragma once

namespace heritage::study::store {

const char* heritage_version();     // e.g. "0.1.0"
const char* heritage_git_commit();  // full SHA-1 hex, with "-dirty" for uncommitted changes, or "unknown"

}  // namespace heritage::study::store
