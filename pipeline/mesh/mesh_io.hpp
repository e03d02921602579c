// Mesh files through Draco: `.drc` (Draco's bitstream), and `.obj` / `.ply`
// through Draco's own readers. Positions, triangles and, when present, one
// texture coordinate per point. Every mesh is validated (mesh.hpp) before it
// is returned; a missing, truncated or garbage file is an InputError naming
// the file. writeDracoMesh is the lossless encoder of the shipped meshes:
// sequential connectivity and unquantized float positions, so decoding gives
// back the same vertices, in the same order, to the bit.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "pipeline/mesh/mesh.hpp"

namespace pipeline {

TriangleMesh loadMesh(const std::string& path);

// A .drc bitstream in memory; `where` names it in errors.
TriangleMesh decodeDracoMesh(std::span<const char> bytes, const std::string& where);

std::vector<char> encodeDracoMeshLossless(const TriangleMesh& mesh);
void writeDracoMesh(const std::string& path, const TriangleMesh& mesh);

}  // namespace pipeline
