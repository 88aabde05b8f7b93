// The build's version: the project version and the git commit it was built from,
// "0.1.0+g0123456789ab" (".dirty" appended for a tree with uncommitted changes, "+unknown"
// outside a git checkout). Generated at every build (toolchain/cmake/DpVersion.cmake).
#pragma once

namespace dp {

/// Static string, valid for the program's life. O(1).
[[nodiscard]] const char* build_version() noexcept;

}  // namespace dp
