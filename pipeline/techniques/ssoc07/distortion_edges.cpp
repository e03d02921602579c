#include "pipeline/techniques/ssoc07/distortion_edges.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <glm/geometric.hpp>

#include "pipeline/geometry/silhouettes.hpp"
#include "shaders_cpp/ssoc07/ssoc_programs.hpp"

namespace pipeline {

std::vector<WorldEdge> lightSilhouettes(const Scene& scene, const SceneGeometry& geometry,
                                        const glm::dvec3& light) {
  std::vector<WorldEdge> out;
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    if (!scene.objects[o].casts) continue;
    const TriangleMesh& mesh = scene.objects[o].mesh;
    for (const SilhouetteEdge& e :
         silhouetteEdges(geometry.objects[o].adjacency, trianglesFacing(mesh, light)))
      out.push_back({glm::dvec3(mesh.positions[e.from]), glm::dvec3(mesh.positions[e.to])});
  }
  return out;
}

namespace {

glm::dvec4 clip(const Mat4& m, const glm::dvec3& p, double w) {
  return clipCoordinates(m, glm::dvec4(p, w));
}

// [t0, t1] of the segment c(t) = c0 + t (c1 - c0) where w >= near and
// |x|, |y| <= 2 w; false when nothing is left.
bool clipSegment(const glm::dvec4& c0, const glm::dvec4& c1, double near, double& t0, double& t1) {
  t0 = 0.0;
  t1 = 1.0;
  const auto keep = [&](double g0, double g1) {  // g(t) >= 0
    if (g0 < 0.0 && g1 < 0.0) return false;
    if (g0 < 0.0) t0 = std::max(t0, g0 / (g0 - g1));
    if (g1 < 0.0) t1 = std::min(t1, g0 / (g0 - g1));
    return t0 < t1;
  };
  return keep(c0.w - near, c1.w - near) && keep(2 * c0.w - c0.x, 2 * c1.w - c1.x) &&
         keep(2 * c0.w + c0.x, 2 * c1.w + c1.x) && keep(2 * c0.w - c0.y, 2 * c1.w - c1.y) &&
         keep(2 * c0.w + c0.y, 2 * c1.w + c1.y);
}

}  // namespace

FaceEdges faceEdges(const std::vector<WorldEdge>& edges, const Mat4& vp, const glm::dvec3& light,
                    double radius, bool oblique, double near, double far) {
  FaceEdges face;
  for (const WorldEdge& e : edges) {
    const glm::dvec4 c0 = clip(vp, e.from, 1.0), c1 = clip(vp, e.to, 1.0);
    double t0 = 0.0, t1 = 0.0;
    if (!clipSegment(c0, c1, near, t0, t1)) continue;
    const glm::dvec4 ca = c0 + (c1 - c0) * t0, cb = c0 + (c1 - c0) * t1;
    const glm::dvec2 a(ca.x / ca.w, ca.y / ca.w), b(cb.x / cb.w, cb.y / cb.w);
    const glm::dvec2 ab = b - a;
    const double len = glm::length(ab);
    if (!(len > 1e-12)) continue;  // an edge along a light ray: its neighbours hold it
    // The outward direction in 3D (the side quad's normal, out of the
    // shadow volume) and its image at the edge's midpoint.
    const glm::dvec3 out = glm::cross(e.to - e.from, light - e.from);
    const glm::dvec4 cm = (ca + cb) * 0.5, dn = clip(vp, out, 0.0);
    const glm::dvec2 image(dn.x * cm.w - cm.x * dn.w, dn.y * cm.w - cm.y * dn.w);
    glm::dvec2 n(-ab.y / len, ab.x / len);
    if (glm::dot(n, image) < 0.0) n = -n;
    const shaders::SsocEdge<double> s{a, b, 1.0 / ca.w, 1.0 / cb.w, n};
    const double depth = std::max(s.inv_za, s.inv_zb) - 1.0 / far;
    double reach = std::min(radius * depth, kMaxSsocReach);
    if (oblique) {  // the widest image radius over the quad's corners, from the plain reach
      const glm::dvec2 t = ab / len;
      double r = radius;
      for (const glm::dvec2& c :
           {a - t * reach, b + t * reach, a - t * reach + n * reach, b + t * reach + n * reach,
            a - t * reach - n * reach, b + t * reach - n * reach})
        r = std::max(r, shaders::imageRadius(radius, true, c, n));
      reach = std::min(r * depth, kMaxSsocReach);
    }
    // A quad wholly off the face's image draws nothing: leave it out (its
    // guard is 2 texels, at most 0.25 at the smallest map).
    const double pad = reach + 0.25;
    if (std::min(a.x, b.x) - pad > 1.0 || std::max(a.x, b.x) + pad < -1.0 ||
        std::min(a.y, b.y) - pad > 1.0 || std::max(a.y, b.y) + pad < -1.0)
      continue;
    face.edges.push_back(s);
    face.reach.push_back(reach);
  }
  return face;
}

double faceFar(const CubeShadowMaps& maps, int face) {
  float deepest = 0.0f;
  for (int j = 0; j < maps.size; ++j)
    for (int i = 0; i < maps.size; ++i)
      deepest = std::max(deepest, maps.faces[face]->depthAt(i, j));
  return shaders::linearDepth(double(deepest), maps.near, maps.far);
}

std::vector<glm::vec4> distortionQuads(const FaceEdges& face, bool inner, double guard) {
  std::vector<glm::vec4> v;
  v.reserve(face.edges.size() * 6);
  for (size_t k = 0; k < face.edges.size(); ++k) {
    const shaders::SsocEdge<double>& e = face.edges[k];
    const glm::dvec2 t = glm::normalize(e.b - e.a), n = inner ? -e.n : e.n;
    const double h = face.reach[k] + guard;
    const glm::dvec2 p0 = e.a - t * h - n * guard, p1 = e.b + t * h - n * guard,
                     p2 = e.b + t * h + n * h, p3 = e.a - t * h + n * h;
    for (const glm::dvec2& p : {p0, p1, p2, p0, p2, p3})
      v.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y), 0.0f, 1.0f);
  }
  return v;
}

std::unique_ptr<raster::ColorSurface> edgeTexture(const FaceEdges& face) {
  const int per_row = shaders::kSsocEdgesPerRow;
  const int count = static_cast<int>(face.edges.size());
  const int width = 2 * std::clamp(count, 1, per_row);
  const int height = std::max(1, (count + per_row - 1) / per_row);
  auto s = std::make_unique<raster::ColorSurface>(width, height, raster::ColorFormat::RGBA32F);
  s->clearColor(glm::vec4(0.0f));
  for (int k = 0; k < count; ++k) {
    const shaders::SsocEdge<double>& e = face.edges[k];
    const float texels[8] = {static_cast<float>(e.a.x),    static_cast<float>(e.a.y),
                             static_cast<float>(e.b.x),    static_cast<float>(e.b.y),
                             static_cast<float>(e.inv_za), static_cast<float>(e.inv_zb),
                             static_cast<float>(e.n.x),    static_cast<float>(e.n.y)};
    std::memcpy(s->row(k / per_row) + static_cast<size_t>(k % per_row) * 2 * 16, texels,
                sizeof texels);
  }
  return s;
}

}  // namespace pipeline
