// Meshes through Draco: the shipped bunny's counts and topology, lossless
// round trips, Draco's OBJ reader, and every kind of bad mesh file.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

#include "pipeline/mesh/mesh_io.hpp"
#include "pipeline/mesh/obj_mesh.hpp"
#include "pipeline/mesh/procedural_meshes.hpp"
#include "pipeline/scene/input_error.hpp"
#include "tests/pipeline/test_paths.hpp"

namespace {

using pipeline::InputError;
using pipeline::TriangleMesh;
using testing_support::dataPath;

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(MeshIo, BunnyDecodesWithItsCountsClosedAndManifold) {
  const TriangleMesh m = pipeline::loadMesh(dataPath("meshes/bunny.drc"));
  EXPECT_EQ(m.positions.size(), 1839u);
  EXPECT_EQ(m.triangles.size(), 3674u);
  const pipeline::MeshTopology t = pipeline::analyzeTopology(m);
  EXPECT_EQ(t.vertices, 1839u);
  EXPECT_EQ(t.edges, 5511u);  // shared/data/README.md
  EXPECT_TRUE(t.closed());
  EXPECT_TRUE(t.manifold());
  EXPECT_EQ(t.degenerate_triangles, 0u);
}

TEST(MeshIo, ShippedBunnyIsTheSourceNormalisedAsSceneMdSays) {
  // Height exactly 1 (bbox min y 0, max y 1) after normalisation in double.
  const TriangleMesh m = pipeline::loadMesh(dataPath("meshes/bunny.drc"));
  float lo = 1e9f, hi = -1e9f;
  for (const glm::vec3& p : m.positions) {
    lo = std::min(lo, p.y);
    hi = std::max(hi, p.y);
  }
  EXPECT_EQ(lo, 0.0f);
  EXPECT_EQ(hi, 1.0f);
  // Same vertex and face order as data/sources/bunny.obj (sequential encoding).
  const TriangleMesh src = pipeline::readObj(dataPath("sources/bunny.obj"));
  EXPECT_EQ(m.triangles, src.triangles);
}

TEST(MeshIo, LosslessEncodingRoundTripsEveryBit) {
  TriangleMesh m = pipeline::makeIcosphere(1);
  m.positions[3].x = 1.0e-40f;  // a denormal survives too
  m.uvs.assign(m.positions.size(), glm::vec2(0.25f, 0.75f));
  m.uvs[5] = {-0.0f, 3.0e38f};
  const std::vector<char> bytes = pipeline::encodeDracoMeshLossless(m);
  const TriangleMesh back = pipeline::decodeDracoMesh(bytes, "memory");
  ASSERT_EQ(back.positions.size(), m.positions.size());
  EXPECT_EQ(0, std::memcmp(back.positions.data(), m.positions.data(),
                           m.positions.size() * sizeof(glm::vec3)));
  EXPECT_EQ(0, std::memcmp(back.uvs.data(), m.uvs.data(), m.uvs.size() * sizeof(glm::vec2)));
  EXPECT_EQ(back.triangles, m.triangles);
}

TEST(MeshIo, ObjAndPlyThroughDracosReaders) {
  const std::string dir = testing_support::scratchDir();
  testing_support::writeText(dir + "/quad.obj",
                             "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n");
  const TriangleMesh m = pipeline::loadMesh(dir + "/quad.obj");
  EXPECT_EQ(m.triangles.size(), 2u);
  EXPECT_EQ(pipeline::analyzeTopology(m).boundary_edges, 4u);
  testing_support::writeText(dir + "/tri.ply",
                             "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                             "property float y\nproperty float z\nelement face 1\n"
                             "property list uchar int vertex_indices\nend_header\n"
                             "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(pipeline::loadMesh(dir + "/tri.ply").triangles.size(), 1u);
}

TEST(MeshIo, BadFilesAreInputErrorsNamingTheFile) {
  const std::string dir = testing_support::scratchDir();
  EXPECT_NE(errorOf([&] {
              pipeline::loadMesh(dir + "/missing.drc");
            }).find("missing.drc: no such mesh file"),
            std::string::npos);
  // Truncated .drc.
  const std::string full = testing_support::readText(dataPath("meshes/bunny.drc"));
  testing_support::writeText(dir + "/truncated.drc", full.substr(0, full.size() / 2));
  EXPECT_NE(errorOf([&] { pipeline::loadMesh(dir + "/truncated.drc"); }).find("truncated.drc: "),
            std::string::npos);
  testing_support::writeText(dir + "/garbage.drc", "this is not draco at all");
  EXPECT_NE(errorOf([&] {
              pipeline::loadMesh(dir + "/garbage.drc");
            }).find("garbage.drc: not a Draco triangle mesh"),
            std::string::npos);
  testing_support::writeText(dir + "/garbage.obj", "hello\nworld 1 2 3\n");
  EXPECT_EQ(errorOf([&] { pipeline::loadMesh(dir + "/garbage.obj"); }),
            dir + "/garbage.obj:1: unsupported OBJ statement 'hello'");
  // What Draco 1.5.5's OBJ reader would read out of bounds (found by fuzzing).
  testing_support::writeText(dir + "/index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4394141\n");
  EXPECT_EQ(errorOf([&] { pipeline::loadMesh(dir + "/index.obj"); }),
            dir + "/index.obj:4: face index '4394141' is out of range (3 vertices so far)");
  testing_support::writeText(dir + "/loose.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf+1 2 3\n");
  EXPECT_EQ(errorOf([&] { pipeline::loadMesh(dir + "/loose.obj"); }),
            dir + "/loose.obj:4: unsupported OBJ statement 'f+1'");
  testing_support::writeText(dir + "/slash.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1 2 3\n");
  EXPECT_EQ(errorOf([&] { pipeline::loadMesh(dir + "/slash.obj"); }),
            dir + "/slash.obj:4: face index '1' is out of range (0 texture coordinates so far)");
  testing_support::writeText(dir + "/mesh.stl", "solid");
  EXPECT_NE(
      errorOf([&] { pipeline::loadMesh(dir + "/mesh.stl"); }).find("unknown mesh format '.stl'"),
      std::string::npos);
}

TEST(MeshIo, ValidationRefusesEmptyNonFiniteAndOutOfRange) {
  TriangleMesh m;
  EXPECT_NE(errorOf([&] { pipeline::validateMesh(m, "m"); }).find("m: empty mesh"),
            std::string::npos);
  m = pipeline::makeBox(1, 1, 1);
  m.positions[2].y = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(errorOf([&] { pipeline::validateMesh(m, "m"); }).find("vertex 2 has a non-finite"),
            std::string::npos);
  m = pipeline::makeBox(1, 1, 1);
  m.triangles[4][1] = 8;
  EXPECT_NE(errorOf([&] { pipeline::validateMesh(m, "m"); }).find("triangle 4 uses vertex 8 of 8"),
            std::string::npos);
}

TEST(MeshTopology, CountsBoundaryNonManifoldAndInconsistentEdges) {
  // Three triangles on one edge: non-manifold; their other edges are boundaries.
  TriangleMesh fan;
  fan.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  fan.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  pipeline::MeshTopology t = pipeline::analyzeTopology(fan);
  EXPECT_EQ(t.edges, 7u);
  EXPECT_EQ(t.nonmanifold_edges, 1u);
  EXPECT_EQ(t.boundary_edges, 6u);
  // Two triangles traversing their shared edge the same way.
  TriangleMesh flipped;
  flipped.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  flipped.triangles = {{0, 1, 2}, {1, 2, 3}};
  t = pipeline::analyzeTopology(flipped);
  EXPECT_EQ(t.inconsistent_edges, 1u);
  EXPECT_FALSE(t.manifold());
  // Welding by exact position: split seams are one surface.
  TriangleMesh split = pipeline::makeBox(1, 1, 1);
  split.positions.push_back(split.positions[0]);
  split.triangles[0][0] = 8;
  EXPECT_TRUE(pipeline::analyzeTopology(split).closed());
}

TEST(ProceduralMeshes, ClosedManifoldAndOfTheStatedSize) {
  for (const TriangleMesh& m :
       {pipeline::makeCylinder(1, 1, 48), pipeline::makeIcosphere(3), pipeline::makeBox(1, 2, 3),
        pipeline::makeTorus(1, 0.3, 64, 24), pipeline::makeAcutePrism(8, 1, 0.02)}) {
    const pipeline::MeshTopology t = pipeline::analyzeTopology(m);
    EXPECT_TRUE(t.closed() && t.manifold()) << m.triangles.size() << " triangles";
    EXPECT_EQ(t.degenerate_triangles, 0u);
  }
  EXPECT_EQ(pipeline::makeIcosphere(3).triangles.size(), 1280u);
  const TriangleMesh terrain = pipeline::makeTerrain(224, 10, 0.35, 6, 20021);
  EXPECT_EQ(terrain.triangles.size(), 100352u);
  EXPECT_EQ(pipeline::analyzeTopology(terrain).boundary_edges, 4u * 224u);
}

TEST(ProceduralMeshes, TeapotWeldedStaysOpenWith64BoundaryEdges) {
  const TriangleMesh t = pipeline::loadMesh(dataPath("meshes/teapot.drc"));
  const pipeline::MeshTopology topo = pipeline::analyzeTopology(t);
  EXPECT_EQ(topo.vertices, 529u);  // shared/data/README.md
  EXPECT_EQ(t.triangles.size(), 992u);
  EXPECT_EQ(topo.boundary_edges, 64u);
}

}  // namespace

namespace {

TEST(MeshIo, ExceptionsFromDracosReadersAreInputErrors) {
  // A PLY header whose element count makes Draco's reader throw
  // std::length_error (found by the mesh fuzzer; tests/fuzz/regressions).
  const std::string path =
      std::string(PENUMBRA_SOURCE_DIR) + "/tests/fuzz/regressions/ply_length_error.ply";
  const std::string dir = testing_support::scratchDir();
  std::filesystem::copy_file(path, dir + "/bad.ply");
  try {
    pipeline::loadMesh(dir + "/bad.ply");
    FAIL() << "no error";
  } catch (const pipeline::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(dir + "/bad.ply: ", 0), 0u) << e.what();
  }
}

}  // namespace
