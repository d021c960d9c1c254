// The tool's version and the source revision it was built from, for the generated header's
// provenance and `--version`. The revision is read from git at every build (tuner/revision.cmake
// rewrites the generated source only when it changes), so it never goes stale between configures.
#pragma once
#include <string>

namespace tvc::tuner {

// "1.2.0": the project version of CMakeLists.txt.
std::string ToolVersion();

// The short git revision of the source tree at build time, with "-dirty" when the tree had
// uncommitted changes; "unknown" outside a git checkout.
std::string SourceRevision();

}  // namespace tvc::tuner
