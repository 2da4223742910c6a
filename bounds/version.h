#pragma once
/// @file
/// Version and git commit of this build, for provenance in reports and `--version`.

namespace fbv::bounds {

/// The project version (CMake project VERSION).
const char* Version();
/// The git commit the binary was built from (12 hex digits, "-dirty" when the tracked tree had
/// uncommitted changes, "unknown" outside a checkout). Refreshed at every build.
const char* GitCommit();

}  // namespace fbv::bounds
