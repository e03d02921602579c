// libFuzzer target: any bytes as a scene file. Bad input must end in one
// pipeline::InputError; any other exception, crash, leak or undefined
// behaviour is a bug. Mesh paths resolve against data/scenes, so seeds from
// data/scenes load their real meshes.
#include <cstddef>
#include <cstdint>
#include <string>

#include "pipeline/scene/data_dir.hpp"
#include "pipeline/scene/input_error.hpp"
#include "pipeline/scene/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    pipeline::parseScene(text, "fuzz.json", pipeline::sceneDirectory());
  } catch (const pipeline::InputError&) {
  }
  return 0;
}
