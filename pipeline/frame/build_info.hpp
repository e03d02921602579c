// Which penumbra wrote a file: the project version and the commit the build
// was made from (cmake/build_info.cmake, refreshed at every build;
// "unknown" outside a git checkout, "-dirty" with uncommitted changes).
// Every JSON penumbra writes carries both (buildInfoJson).
#pragma once

#include <nlohmann/json.hpp>

namespace pipeline {

const char* penumbraVersion();
const char* penumbraCommit();

// {"version": ..., "commit": ...}
inline nlohmann::json buildInfoJson() {
  return {{"version", penumbraVersion()}, {"commit", penumbraCommit()}};
}

}  // namespace pipeline
