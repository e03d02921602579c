#include "pipeline/scene/data_dir.hpp"

#include <cstdlib>
#include <filesystem>

#if !defined(PENUMBRA_SOURCE_DATA_DIR) || !defined(PENUMBRA_INSTALL_DATA_DIR)
#error "the build defines PENUMBRA_SOURCE_DATA_DIR and PENUMBRA_INSTALL_DATA_DIR"
#endif

namespace pipeline {

std::string dataDirectory() {
  if (const char* env = std::getenv("PENUMBRA_DATA_DIR")) return env;
  std::error_code ec;
  if (std::filesystem::is_directory(PENUMBRA_SOURCE_DATA_DIR, ec)) return PENUMBRA_SOURCE_DATA_DIR;
  return PENUMBRA_INSTALL_DATA_DIR;
}

std::string meshDirectory() {
  return dataDirectory() + "/meshes";
}
std::string sceneDirectory() {
  return dataDirectory() + "/scenes";
}

}  // namespace pipeline
