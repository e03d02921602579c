#include "pipeline/techniques/ssoc07/ssoc07_exact.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "pipeline/passes/surface_ids.hpp"
#include "pipeline/techniques/ssoc07/ssoc_counts.hpp"
#include "pipeline/techniques/ssoc07/ssoc_cube.hpp"
#include "shaders_cpp/ssoc07/ssoc_distortion.hpp"

namespace pipeline {

namespace {

using Texel = shaders::DistortionTexel<double>;

// The Maps of ssocVisibility, in double.
struct ExactMaps {
  SsocCubeD cube;
  double near = 0.0, far = 0.0;
  bool one_map = false;
  std::array<std::vector<float>, 6> depth;                   // the shadow maps' texels
  std::array<std::vector<float>, 6> scene;                   // every object's depth
  std::array<std::array<std::vector<Texel>, 6>, 2> regions;  // [inner][face]

  size_t at(int i, int j) const { return static_cast<size_t>(j) * cube.size + i; }
  double windowDepth(int face, int i, int j) const { return depth[face][at(i, j)]; }
  double viewDepth(int face, int i, int j) const {
    return shaders::linearDepth(windowDepth(face, i, j), near, far);
  }
  Texel texel(bool inner, int face, int i, int j) const {
    const std::vector<Texel>& map = regions[one_map ? 0 : inner ? 1 : 0][face];
    return map.empty() ? Texel{} : map[at(i, j)];
  }
  shaders::SsocLocation<double> locate(int face, const glm::dvec2& u, const glm::dvec3& p) const {
    return cube.locate(face, u, p);
  }
};

// One edge's quad on one side into a face's map: every texel centre of
// its bounds judged by distortionTexel, the nearest kept (ties: the first,
// as the depth test's LESS keeps the first drawn).
void rasterizeQuad(ExactMaps& m, int face, const FaceEdges& edges, size_t k, bool inner,
                   double radius, bool oblique, double guard, std::vector<Texel>& map,
                   std::vector<double>& nearest) {
  const int size = m.cube.size;
  const std::vector<glm::vec4> quad =
      distortionQuads({{edges.edges[k]}, {edges.reach[k]}}, inner, guard);
  double lo_x = 1e300, hi_x = -1e300, lo_y = 1e300, hi_y = -1e300;
  for (const glm::vec4& v : quad) {
    lo_x = std::min(lo_x, double(v.x));
    hi_x = std::max(hi_x, double(v.x));
    lo_y = std::min(lo_y, double(v.y));
    hi_y = std::max(hi_y, double(v.y));
  }
  const auto column = [&](double x) { return (x * 0.5 + 0.5) * size; };
  const auto row = [&](double y) { return (0.5 - y * 0.5) * size; };
  const int i0 = std::max(0, static_cast<int>(std::floor(column(lo_x))) - 1);
  const int i1 = std::min(size - 1, static_cast<int>(std::ceil(column(hi_x))) + 1);
  const int j0 = std::max(0, static_cast<int>(std::floor(row(hi_y))) - 1);
  const int j1 = std::min(size - 1, static_cast<int>(std::ceil(row(lo_y))) + 1);
  const auto outside = [&](const glm::dvec2& v) {
    const int i = std::clamp(static_cast<int>(std::floor(column(v.x))), 0, size - 1);
    const int j = std::clamp(static_cast<int>(std::floor(row(v.y))), 0, size - 1);
    return shaders::linearDepth(double(m.scene[face][m.at(i, j)]), m.near, m.far);
  };
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      double distance = 0.0;
      const Texel t = shaders::distortionTexel(edges.edges[k], m.cube.texelNdc(i, j), inner, radius,
                                               oblique, 4.0 / size, outside, distance);
      if (!t.covered || !(distance < nearest[m.at(i, j)])) continue;
      nearest[m.at(i, j)] = distance;
      map[m.at(i, j)] = t;
    }
  }
}

ExactMaps exactMaps(const CubeShadowMaps& maps, const CubeShadowMaps& scene,
                    const std::vector<WorldEdge>& edges, const glm::dvec3& light, double radius,
                    const SsocOptions& o) {
  ExactMaps m;
  m.cube = doubleCube(maps);
  m.near = maps.near;
  m.far = maps.far;
  m.one_map = o.one_map;
  const size_t n = static_cast<size_t>(maps.size) * maps.size;
  const double guard = 4.0 / maps.size;
  for (int f = 0; f < 6; ++f) {
    m.depth[f].resize(n);
    m.scene[f].resize(n);
    for (int j = 0; j < maps.size; ++j) {
      for (int i = 0; i < maps.size; ++i) {
        m.depth[f][m.at(i, j)] = maps.faces[f]->depthAt(i, j);
        m.scene[f][m.at(i, j)] = scene.faces[f]->depthAt(i, j);
      }
    }
    const FaceEdges face = faceEdges(edges, maps.view_projections[f], light, radius, o.oblique,
                                     maps.near, faceFar(scene, f));
    for (int s = 0; s < (o.one_map ? 1 : 2) && !face.edges.empty(); ++s) {
      m.regions[s][f].assign(n, Texel{});
      std::vector<double> nearest(n, std::numeric_limits<double>::infinity());
      for (const bool inner : {false, true}) {
        if (!o.one_map && inner != (s == 1)) continue;
        for (size_t k = 0; k < face.edges.size(); ++k)
          rasterizeQuad(m, f, face, k, inner, radius, o.oblique, guard, m.regions[s][f], nearest);
      }
    }
  }
  return m;
}

}  // namespace

void ssoc07ExactTwin(VisibilityPass& pass, const SsocOptions& o, const CubeShadowMaps& maps,
                     const CubeShadowMaps& scene, const std::vector<WorldEdge>& edges,
                     double radius) {
  const glm::dvec3 light = pass.scene.lights[pass.light].center;
  PassScope twin(pass.log, "exact twin (CPU, double)");
  const ExactMaps m = exactMaps(maps, scene, edges, light, radius, o);
  const shaders::SsocChain<double> chain{
      radius, o.bias, o.same_cos, o.same_texels * 2.0 / maps.size, o.chain, o.oblique};
  const SurfaceIds ids = surfaceIds(pass.device, pass.framebuffer, pass.geometry);
  const Mat4 inv = inverse(pass.geometry.view_projection);
  SsocCaseTotals totals;
  for (int y = 0; y < pass.geometry.height; ++y) {
    float* row = reinterpret_cast<float*>(pass.visibility.row(y));
    for (int x = 0; x < pass.geometry.width; ++x) {
      const std::optional<glm::dvec3> p = exactReceiverPoint(pass.scene, ids, inv, x, y);
      if (!p) continue;
      shaders::SsocCases cases;
      row[x] = static_cast<float>(shaders::ssocVisibility(m, chain, o.bilinear, light, *p, cases));
      totals.add(cases);
    }
  }
  totals.record(pass.log);
  twin.end({{"V", &pass.visibility, nullptr}});
}

}  // namespace pipeline
