// pipeline/geometry: adjacency, silhouettes from a point, potential
// silhouettes from an area light, the shadow volume (closed with its caps,
// for closed, open and non-manifold meshes alike) and the eye-in-volume test,
// on boxes and triangles whose answers are counted by hand.
#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>
#include <tuple>

#include <glm/geometric.hpp>

#include "pipeline/geometry/light_samples.hpp"
#include "pipeline/geometry/silhouettes.hpp"
#include "pipeline/mesh/procedural_meshes.hpp"

namespace {

using pipeline::EdgeAdjacency;
using pipeline::TriangleMesh;

// The unit box [-1, 1]^3: 8 welded corners, 12 triangles, 18 edges (one
// diagonal per face).
TriangleMesh box() {
  return pipeline::makeBox(1.0, 1.0, 1.0);
}

TEST(Geometry, BoxAdjacencyIsClosedAndConsistent) {
  const TriangleMesh m = box();
  const EdgeAdjacency adj = pipeline::buildEdgeAdjacency(m);
  ASSERT_EQ(m.triangles.size(), 12u);
  EXPECT_EQ(adj.edges.size(), 18u);
  for (const auto& e : adj.edges) {
    ASSERT_EQ(e.faces.size(), 2u);
    EXPECT_NE(e.faces[0].second, e.faces[1].second);  // traversed both ways
  }
}

TEST(Geometry, SilhouetteOfABoxFromAbove) {
  const TriangleMesh m = box();
  const EdgeAdjacency adj = pipeline::buildEdgeAdjacency(m);
  const auto facing = pipeline::trianglesFacing(m, {0.0, 10.0, 0.0});
  size_t n_facing = 0;
  for (bool f : facing)
    n_facing += f;
  EXPECT_EQ(n_facing, 2u);  // the top face's two triangles
  const auto sil = pipeline::silhouetteEdges(adj, facing);
  ASSERT_EQ(sil.size(), 4u);  // its four edges; the diagonal cancels
  for (const auto& e : sil) {
    EXPECT_EQ(e.multiplicity, 1);
    EXPECT_EQ(m.positions[e.from].y, 1.0f);
    EXPECT_EQ(m.positions[e.to].y, 1.0f);
  }
}

TEST(Geometry, OpenAndNonManifoldEdgesCountPerFace) {
  // One triangle: its three edges are silhouettes when it faces the light.
  TriangleMesh tri;
  tri.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  tri.triangles = {{0, 1, 2}};
  const EdgeAdjacency a1 = pipeline::buildEdgeAdjacency(tri);
  EXPECT_EQ(pipeline::silhouetteEdges(a1, pipeline::trianglesFacing(tri, {0, 0, 1})).size(), 3u);
  EXPECT_EQ(pipeline::silhouetteEdges(a1, pipeline::trianglesFacing(tri, {0, 0, -1})).size(), 0u);
  // Three triangles on the edge (0,0,0)-(1,0,0), all facing +z, the same way
  // round: the shared edge's count is 3, so its quad is drawn three times.
  TriangleMesh fan;
  fan.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 2, 0.5f}, {0, 3, -0.5f}};
  fan.triangles = {{0, 1, 2}, {0, 1, 3}, {0, 1, 4}};
  const EdgeAdjacency a3 = pipeline::buildEdgeAdjacency(fan);
  const auto sil = pipeline::silhouetteEdges(a3, pipeline::trianglesFacing(fan, {0.2, 0.2, 10}));
  int shared = 0;
  for (const auto& e : sil)
    if (fan.positions[e.from].y == 0.0f && fan.positions[e.to].y == 0.0f) shared = e.multiplicity;
  EXPECT_EQ(shared, 3);
}

// Net count of every directed edge of the volume: 0 everywhere iff closed.
bool closed(const pipeline::ShadowVolumeMesh& v) {
  using Key = std::tuple<double, double, double, double>;
  auto key = [&](uint32_t i) {
    const glm::dvec4& p = v.positions[i];
    return Key{p.x, p.y, p.z, p.w};
  };
  std::map<std::pair<Key, Key>, int> net;
  for (const auto& t : v.triangles) {
    for (int k = 0; k < 3; ++k) {
      const Key a = key(t[k]), b = key(t[(k + 1) % 3]);
      if (a < b)
        ++net[{a, b}];
      else
        --net[{b, a}];
    }
  }
  for (const auto& [edge, n] : net)
    if (n != 0) return false;
  return true;
}

TEST(Geometry, ShadowVolumeWithCapsIsClosedForClosedOpenAndNonManifoldMeshes) {
  TriangleMesh tri;
  tri.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  tri.triangles = {{0, 1, 2}};
  TriangleMesh fan;
  fan.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 2, 0.5f}, {0, 3, -0.5f}};
  fan.triangles = {{0, 1, 2}, {0, 1, 3}, {0, 1, 4}};
  const glm::dvec3 light(0.3, 0.2, 5.0);
  for (const TriangleMesh& m : {box(), tri, fan}) {
    const EdgeAdjacency adj = pipeline::buildEdgeAdjacency(m);
    for (double distance : {0.0, 50.0}) {
      const auto with_caps = pipeline::shadowVolume(m, adj, light, distance, true);
      EXPECT_TRUE(closed(with_caps)) << distance;
      const auto sides = pipeline::shadowVolume(m, adj, light, distance, false);
      EXPECT_FALSE(closed(sides));  // the caps are what closes it
      EXPECT_EQ(sides.triangles.size(), sides.side_triangles);
      EXPECT_EQ(with_caps.side_triangles, sides.side_triangles);
      size_t at_infinity = 0;
      for (const glm::dvec4& p : with_caps.positions)
        at_infinity += p.w == 0.0;
      EXPECT_EQ(at_infinity > 0, distance == 0.0);
    }
  }
  // The box from (0, 10, 0): 4 side quads, both caps of the top face.
  const TriangleMesh b = box();
  const auto v = pipeline::shadowVolume(b, pipeline::buildEdgeAdjacency(b), {0, 10, 0}, 0.0, true);
  EXPECT_EQ(v.silhouette_edges, 4u);
  EXPECT_EQ(v.side_triangles, 8u);
  EXPECT_EQ(v.triangles.size(), 12u);
  // Light cap: the mesh's own vertices in the mesh's order (the prepass's depth).
  EXPECT_EQ(v.positions[v.triangles[8][0]].w, 1.0);
  EXPECT_EQ(v.positions[v.triangles[9][0]].w, 0.0);  // dark cap at infinity
}

TEST(Geometry, PotentialSilhouettesOfABox) {
  const TriangleMesh m = box();
  const EdgeAdjacency adj = pipeline::buildEdgeAdjacency(m);
  pipeline::Light light;
  light.center = {0.0, 10.0, 0.0};
  light.radius = 0.5;
  EXPECT_EQ(pipeline::potentialSilhouetteEdges(m, adj, light).size(), 4u);
  // The sphere now straddles the plane x = 1 (distance 0.2 < 0.5): that
  // face's 4 edges and its diagonal join the top's 4 (one shared): 8.
  light.center = {1.2, 3.0, 0.0};
  EXPECT_EQ(pipeline::potentialSilhouetteEdges(m, adj, light).size(), 8u);
  // Radius 0.1: wholly in front of x = 1 as of the top, so the outline of
  // the two faces, 3 + 3 edges (their shared edge and diagonals cancel).
  light.radius = 0.1;
  EXPECT_EQ(pipeline::potentialSilhouetteEdges(m, adj, light).size(), 6u);
  // A point light gives exactly its silhouette.
  light.radius = 0.0;
  EXPECT_EQ(pipeline::potentialSilhouetteEdges(m, adj, light).size(),
            pipeline::silhouetteEdges(adj, pipeline::trianglesFacing(m, light.center)).size());
  // A rectangle with two corners each side of x = 1.
  pipeline::Light rect;
  rect.type = pipeline::LightType::Rect;
  rect.center = {1.0, 3.0, 0.0};
  rect.half_u = {0.5, 0.0, 0.0};
  rect.half_v = {0.0, 0.0, 0.5};
  EXPECT_EQ(pipeline::potentialSilhouetteEdges(m, adj, rect).size(), 8u);
  // A disk of radius 0.5 at (1.2, 3, 0): lying flat (normal -y), it reaches
  // 0.5 across x and straddles x = 1 like the sphere (8 edges); stood up in
  // the plane x = 1.2 (normal -x) it reaches 0 across x, so it lies wholly in
  // front of x = 1 and the outline is the 6 edges of radius 0.1's sphere.
  pipeline::Light disk;
  disk.type = pipeline::LightType::Disk;
  disk.center = {1.2, 3.0, 0.0};
  disk.radius = 0.5;
  disk.half_u = {0.5, 0.0, 0.0};
  disk.half_v = {0.0, 0.0, 0.5};  // (1, 0, 0) x (0, 0, 1) = (0, -1, 0)
  ASSERT_EQ(disk.normal(), glm::dvec3(0.0, -1.0, 0.0));
  EXPECT_EQ(pipeline::potentialSilhouetteEdges(m, adj, disk).size(), 8u);
  disk.half_u = {0.0, 0.0, 0.5};
  disk.half_v = {0.0, 0.5, 0.0};  // (0, 0, 1) x (0, 1, 0) = (-1, 0, 0)
  ASSERT_EQ(disk.normal(), glm::dvec3(-1.0, 0.0, 0.0));
  EXPECT_EQ(pipeline::potentialSilhouetteEdges(m, adj, disk).size(), 6u);
}

namespace {
void expectEverySilhouetteIsPotential(const pipeline::Light& light) {
  const TriangleMesh m = pipeline::makeTorus(0.5, 0.2, 24, 12);
  const EdgeAdjacency adj = pipeline::buildEdgeAdjacency(m);
  const auto potential = pipeline::potentialSilhouetteEdges(m, adj, light);
  std::set<std::pair<uint32_t, uint32_t>> allowed;
  for (uint32_t e : potential)
    allowed.insert({adj.edges[e].a, adj.edges[e].b});
  size_t seen = 0;
  std::set<std::pair<uint32_t, uint32_t>> used;
  for (const glm::dvec2& u : pipeline::stratifiedSamples(64, 7)) {
    for (const glm::dvec3& from : {glm::dvec3(0, 5, 0), glm::dvec3(3, 0.1, -2)}) {
      const glm::dvec3 p = pipeline::lightSamplePoint(light, from, u);
      for (const auto& e : pipeline::silhouetteEdges(adj, pipeline::trianglesFacing(m, p))) {
        const auto k = std::minmax(e.from, e.to);
        ASSERT_TRUE(allowed.count({k.first, k.second})) << p.x << " " << p.y << " " << p.z;
        used.insert({k.first, k.second});
        ++seen;
      }
    }
  }
  EXPECT_GT(seen, 0u);
  // Conservative, but not wildly: most potential edges are real for some point.
  EXPECT_GT(used.size() * 2, potential.size());
  EXPECT_LT(potential.size(), adj.edges.size());
}
}  // namespace

TEST(Geometry, EverySilhouetteOfEveryLightPointIsAPotentialSilhouette) {
  pipeline::Light sphere;
  sphere.center = {0.4, 1.0, 0.3};
  sphere.radius = 0.6;
  expectEverySilhouetteIsPotential(sphere);
  // A disk tilted off the torus's axis: its points reach less far than
  // the sphere's along most plane normals, so it has fewer potential edges.
  pipeline::Light disk = sphere;
  disk.type = pipeline::LightType::Disk;
  pipeline::orthonormalFrame(glm::normalize(glm::dvec3(0.3, -1.0, 0.2)), disk.half_u, disk.half_v);
  disk.half_u *= disk.radius;
  disk.half_v *= disk.radius;
  expectEverySilhouetteIsPotential(disk);
  const TriangleMesh m = pipeline::makeTorus(0.5, 0.2, 24, 12);
  const EdgeAdjacency adj = pipeline::buildEdgeAdjacency(m);
  EXPECT_LT(pipeline::potentialSilhouetteEdges(m, adj, disk).size(),
            pipeline::potentialSilhouetteEdges(m, adj, sphere).size());
}

// A disk light's samples lie on the disk itself, whatever point looks at
// it (a sphere's turn to face it), and cover it: some reach 0.9 r.
TEST(Geometry, ADiskLightsSamplesLieOnItsFixedDisk) {
  pipeline::Light disk;
  disk.type = pipeline::LightType::Disk;
  disk.center = {1.0, 2.0, 3.0};
  disk.radius = 0.4;
  const glm::dvec3 n = glm::normalize(glm::dvec3(-0.45, -1.0, -0.3));
  pipeline::orthonormalFrame(n, disk.half_u, disk.half_v);
  disk.half_u *= disk.radius;
  disk.half_v *= disk.radius;
  double farthest = 0.0;
  for (const glm::dvec2& u : pipeline::stratifiedSamples(256, 3)) {
    const glm::dvec3 a = pipeline::lightSamplePoint(disk, {0, 0, 0}, u);
    EXPECT_EQ(a, pipeline::lightSamplePoint(disk, {5, -1, 2}, u));
    EXPECT_NEAR(glm::dot(a - disk.center, n), 0.0, 1e-15);
    EXPECT_LE(glm::length(a - disk.center), disk.radius * (1.0 + 1e-15));
    farthest = std::max(farthest, glm::length(a - disk.center));
  }
  EXPECT_GT(farthest, 0.9 * disk.radius);
}

TEST(Geometry, SegmentHitsMesh) {
  const TriangleMesh m = box();
  EXPECT_TRUE(pipeline::segmentHitsMesh(m, {0, 0, 5}, {0, 0, -5}));
  EXPECT_FALSE(pipeline::segmentHitsMesh(m, {3, 0, 5}, {3, 0, -5}));
  EXPECT_FALSE(pipeline::segmentHitsMesh(m, {0, 0, 5}, {0, 0, 2}));  // stops short
  EXPECT_TRUE(pipeline::segmentHitsMesh(m, {0, 0, 0}, {0, 10, 0}));  // from inside
  // In the plane x = 1 and along an edge: counted (conservative).
  EXPECT_TRUE(pipeline::segmentHitsMesh(m, {1, 0, 5}, {1, 0, -5}));
  EXPECT_TRUE(pipeline::segmentHitsMesh(m, {1, 1, 5}, {1, 1, -5}));
  EXPECT_FALSE(pipeline::segmentHitsMesh(m, {1.001, 0, 5}, {1.001, 0, -5}));
}

}  // namespace
