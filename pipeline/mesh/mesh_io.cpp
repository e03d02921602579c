#include "pipeline/mesh/mesh_io.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include <draco/compression/decode.h>
#include <draco/compression/encode.h>
#include <draco/io/mesh_io.h>
#include <draco/mesh/mesh.h>

#include "pipeline/io/atomic_file.hpp"
#include "pipeline/scene/input_error.hpp"

namespace pipeline {
namespace {

TriangleMesh fromDraco(const draco::Mesh& dm, const std::string& where) {
  const draco::PointAttribute* pos = dm.GetNamedAttribute(draco::GeometryAttribute::POSITION);
  if (pos == nullptr || pos->num_components() != 3) {
    throw InputError(where + ": no 3-component position attribute");
  }
  const draco::PointAttribute* uv = dm.GetNamedAttribute(draco::GeometryAttribute::TEX_COORD);
  if (uv != nullptr && uv->num_components() != 2) uv = nullptr;
  TriangleMesh mesh;
  mesh.positions.resize(dm.num_points());
  if (uv != nullptr) mesh.uvs.resize(dm.num_points());
  for (uint32_t i = 0; i < dm.num_points(); ++i) {
    float p[3];
    if (!pos->ConvertValue<float, 3>(pos->mapped_index(draco::PointIndex(i)), p)) {
      throw InputError(where + ": position " + std::to_string(i) + " cannot be read as float");
    }
    mesh.positions[i] = {p[0], p[1], p[2]};
    if (uv != nullptr) {
      float t[2];
      if (!uv->ConvertValue<float, 2>(uv->mapped_index(draco::PointIndex(i)), t)) {
        throw InputError(where + ": texture coordinate " + std::to_string(i) + " unreadable");
      }
      mesh.uvs[i] = {t[0], t[1]};
    }
  }
  mesh.triangles.resize(dm.num_faces());
  for (uint32_t f = 0; f < dm.num_faces(); ++f) {
    const draco::Mesh::Face& face = dm.face(draco::FaceIndex(f));
    mesh.triangles[f] = {face[0].value(), face[1].value(), face[2].value()};
  }
  validateMesh(mesh, where);
  return mesh;
}

// Draco 1.5.5's OBJ reader trusts its input: a face index past the last
// vertex, or a loosely written statement ("f+1 2 3"), reads out of bounds
// (both found by tests/fuzz/mesh_fuzz.cpp). So an .obj file must first pass
// this strict grammar, and only then goes to Draco: statements v (3 or 4
// numbers), vt (1 to 3), vn (3), f (3 or more corners i, i/j, i//k, i/j/k,
// 1-based or negative, referring to elements defined before), o, g, s,
// usemtl, mtllib, and # comments; every number a whole token.
void checkObjGrammar(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  int64_t counts[3] = {0, 0, 0};  // v, vt, vn
  auto fail = [&](int line_no, const std::string& what) {
    throw InputError(path + ":" + std::to_string(line_no) + ": " + what);
  };
  auto isNumber = [](const std::string& t) {
    char* end = nullptr;
    std::strtod(t.c_str(), &end);
    return !t.empty() && *end == '\0';
  };
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    std::istringstream s(line);
    std::string tag;
    if (!(s >> tag) || tag[0] == '#') continue;
    std::vector<std::string> args;
    for (std::string t; s >> t;)
      args.push_back(t);
    if (tag == "v" || tag == "vt" || tag == "vn") {
      const size_t lo = tag == "vt" ? 1 : 3, hi = tag == "v" ? 4 : 3;
      if (args.size() < lo || args.size() > hi)
        fail(line_no, "'" + tag + "' needs " + std::to_string(lo) +
                          (lo == hi ? "" : " to " + std::to_string(hi)) + " numbers");
      for (const std::string& a : args)
        if (!isNumber(a)) fail(line_no, "'" + a + "' is not a number");
      ++counts[tag == "v" ? 0 : tag == "vt" ? 1 : 2];
    } else if (tag == "f") {
      if (args.size() < 3) fail(line_no, "a face needs at least three corners");
      for (const std::string& corner : args) {
        size_t start = 0;
        for (int k = 0; k < 3 && start <= corner.size(); ++k) {
          const size_t slash = corner.find('/', start);
          const std::string item = corner.substr(start, slash - start);
          start = slash == std::string::npos ? corner.size() + 1 : slash + 1;
          if (item.empty() && k > 0) continue;
          char* end = nullptr;
          const long long index = std::strtoll(item.c_str(), &end, 10);
          if (item.empty() || *end != '\0' || index == 0 || index > counts[k] ||
              -index > counts[k]) {
            fail(line_no, "face index '" + item + "' is out of range (" +
                              std::to_string(counts[k]) + " " +
                              (k == 0   ? "vertices"
                               : k == 1 ? "texture coordinates"
                                        : "normals") +
                              " so far)");
          }
        }
        if (start <= corner.size()) fail(line_no, "malformed face corner '" + corner + "'");
      }
    } else if (tag != "o" && tag != "g" && tag != "s" && tag != "usemtl" && tag != "mtllib") {
      fail(line_no, "unsupported OBJ statement '" + tag + "'");
    }
  }
}

}  // namespace

TriangleMesh decodeDracoMesh(std::span<const char> bytes, const std::string& where) {
  draco::DecoderBuffer buffer;
  buffer.Init(bytes.data(), bytes.size());
  const auto type = draco::Decoder::GetEncodedGeometryType(&buffer);
  if (!type.ok() || type.value() != draco::TRIANGULAR_MESH) {
    throw InputError(
        where + ": not a Draco triangle mesh" +
        (type.ok() ? std::string() : std::string(" (") + type.status().error_msg() + ")"));
  }
  draco::Decoder decoder;
  try {
    auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
    if (!decoded.ok()) {
      throw InputError(where + ": corrupt Draco data (" + decoded.status().error_msg_string() +
                       ")");
    }
    return fromDraco(*decoded.value(), where);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {  // e.g. std::bad_alloc on a huge declared size
    throw InputError(where + ": corrupt Draco data (" + e.what() + ")");
  }
}

TriangleMesh loadMesh(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(path + ": no such mesh file");
  const std::string ext = fs::path(path).extension().string();
  if (ext == ".drc") {
    std::ifstream in(path, std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
    if (!in.eof() && in.fail()) throw InputError(path + ": cannot read");
    return decodeDracoMesh(bytes, path);
  }
  if (ext != ".obj" && ext != ".ply") {
    throw InputError(path + ": unknown mesh format '" + ext + "' (expected .drc, .obj or .ply)");
  }
  if (ext == ".obj") checkObjGrammar(path);
  // Draco's PLY reader lets std::length_error escape on a huge element or
  // list count (found by tests/fuzz/mesh_fuzz.cpp): bad input, not a crash.
  try {
    auto read = draco::ReadMeshFromFile(path);
    if (!read.ok()) throw InputError(path + ": " + read.status().error_msg_string());
    return fromDraco(*read.value(), path);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(path + ": unreadable mesh (" + e.what() + ")");
  }
}

std::vector<char> encodeDracoMeshLossless(const TriangleMesh& mesh) {
  draco::Mesh dm;
  dm.set_num_points(static_cast<uint32_t>(mesh.positions.size()));
  auto addAttribute = [&](draco::GeometryAttribute::Type type, int components, const float* data) {
    draco::GeometryAttribute ga;
    ga.Init(type, nullptr, static_cast<int8_t>(components), draco::DT_FLOAT32, false,
            sizeof(float) * components, 0);
    const int id = dm.AddAttribute(ga, true, static_cast<uint32_t>(mesh.positions.size()));
    for (uint32_t i = 0; i < mesh.positions.size(); ++i) {
      dm.attribute(id)->SetAttributeValue(draco::AttributeValueIndex(i), data + components * i);
    }
  };
  addAttribute(draco::GeometryAttribute::POSITION, 3, &mesh.positions[0].x);
  if (!mesh.uvs.empty()) addAttribute(draco::GeometryAttribute::TEX_COORD, 2, &mesh.uvs[0].x);
  for (const auto& t : mesh.triangles) {
    dm.AddFace({draco::PointIndex(t[0]), draco::PointIndex(t[1]), draco::PointIndex(t[2])});
  }
  draco::Encoder encoder;
  // Sequential connectivity keeps vertex and face order; no quantization
  // keeps every float.
  encoder.SetEncodingMethod(draco::MESH_SEQUENTIAL_ENCODING);
  draco::EncoderBuffer buffer;
  const draco::Status status = encoder.EncodeMeshToBuffer(dm, &buffer);
  if (!status.ok()) throw std::runtime_error("Draco encoder: " + status.error_msg_string());
  return {buffer.data(), buffer.data() + buffer.size()};
}

void writeDracoMesh(const std::string& path, const TriangleMesh& mesh) {
  writeFileAtomically(path, encodeDracoMeshLossless(mesh));
}

}  // namespace pipeline
