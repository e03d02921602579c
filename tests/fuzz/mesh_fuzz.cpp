// libFuzzer target: any bytes as a mesh file. Bytes starting with Draco's
// magic go to the in-memory decoder, bytes starting with "ply" through a
// temporary .ply file to Draco's PLY reader, others through a .obj file to
// its OBJ reader. Bad input must end in one pipeline::InputError.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <span>
#include <string>

#include <unistd.h>

#include "pipeline/mesh/mesh_io.hpp"
#include "pipeline/scene/input_error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const char* bytes = reinterpret_cast<const char*>(data);
  try {
    if (size >= 5 && std::memcmp(bytes, "DRACO", 5) == 0) {
      pipeline::decodeDracoMesh(std::span<const char>(bytes, size), "fuzz.drc");
    } else {
      const bool ply = size >= 3 && std::memcmp(bytes, "ply", 3) == 0;
      const std::string path =
          "/tmp/penumbra_mesh_fuzz_" + std::to_string(::getpid()) + (ply ? ".ply" : ".obj");
      std::ofstream(path, std::ios::binary | std::ios::trunc)
          .write(bytes, static_cast<std::streamsize>(size));
      pipeline::loadMesh(path);
    }
  } catch (const pipeline::InputError&) {
  }
  return 0;
}
