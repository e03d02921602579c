// Where penumbra's data (meshes, scenes, goldens) is: $PENUMBRA_DATA_DIR if
// set, else the repository's data/ when it exists (a build tree), else the
// installed copy (share/penumbra/data under the install prefix).
#pragma once

#include <string>

namespace pipeline {

std::string dataDirectory();
std::string meshDirectory();   // dataDirectory() + "/meshes"
std::string sceneDirectory();  // dataDirectory() + "/scenes"

}  // namespace pipeline
