#include "pipeline/mesh_io.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>

#include <draco/compression/decode.h>
#include <draco/compression/encode.h>
#include <draco/io/mesh_io.h>
#include <draco/mesh/mesh.h>

#include "pipeline/atomic_file.hpp"
#include "pipeline/input_error.hpp"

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

}  // namespace

TriangleMesh decodeDracoMesh(std::span<const char> bytes, const std::string& where) {
  draco::DecoderBuffer buffer;
  buffer.Init(bytes.data(), bytes.size());
  const auto type = draco::Decoder::GetEncodedGeometryType(&buffer);
  if (!type.ok() || type.value() != draco::TRIANGULAR_MESH) {
    throw InputError(where + ": not a Draco triangle mesh" +
                     (type.ok() ? std::string() : std::string(" (") + type.status().error_msg() + ")"));
  }
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  if (!decoded.ok()) {
    throw InputError(where + ": corrupt Draco data (" + decoded.status().error_msg_string() + ")");
  }
  return fromDraco(*decoded.value(), where);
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
  auto read = draco::ReadMeshFromFile(path);
  if (!read.ok()) throw InputError(path + ": " + read.status().error_msg_string());
  return fromDraco(*read.value(), path);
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
