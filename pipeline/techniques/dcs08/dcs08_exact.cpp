#include "pipeline/techniques/dcs08/dcs08_exact.hpp"

#include <algorithm>
#include <atomic>
#include <cstring>
#include <memory>
#include <optional>

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>
#include <glm/geometric.hpp>

#include "pipeline/frame/pass_log.hpp"
#include "pipeline/geometry/light_emission.hpp"
#include "pipeline/geometry/silhouettes.hpp"
#include "pipeline/geometry/volume_counts.hpp"
#include "pipeline/geometry/wedge_bounds.hpp"
#include "pipeline/passes/surface_ids.hpp"
#include "pipeline/scene/camera.hpp"
#include "pipeline/techniques/dcs08/dcs_edges.hpp"
#include "shaders_cpp/dcs08/edge_samples.hpp"
#include "shaders_cpp/dcs08/sample_lighting.hpp"

namespace pipeline {
namespace {

using glm::dvec3;

// The hard volumes from the centre, as the stencil pass counts them.
VolumeQuads centreQuads(const VisibilityPass& pass, const dvec3& c, const std::vector<int>& units) {
  const WedgeBounds bounds = wedgeBounds(pass.scene, c);
  const dvec3 eye = pass.scene.camera.eye;
  const double far = 4.0 * (glm::length(bounds.hi - bounds.lo) + glm::length(eye - c) +
                            glm::length(bounds.lo - c) + 1.0);
  return casterVolumeQuads(
      pass.scene,
      [&](size_t i) -> const EdgeAdjacency& { return pass.geometry.objects[i].adjacency; }, eye, c,
      far, units);
}

// P lifted towards the eye along the eye ray (LiftedWorldPosition's rule).
dvec3 liftedPoint(const dvec3& p, const dvec3& eye, double lift) {
  const dvec3 d = eye - p;
  const double len = glm::length(d);
  const double scale = std::max({std::fabs(p.x), std::fabs(p.y), std::fabs(p.z), 1.0});
  return len > 0.0 ? p + d * (lift * scale / len) : p;
}

struct PixelCounts {
  uint64_t terms = 0, negative = 0;
};

// The counters of pixel (x, y) at p: the centre's count, then every edge
// whose wedge holds p adding +-W to the samples it covers.
void pixelCounters(const shaders::DcsLightT<double>& light, const std::vector<DcsEdge>& edges,
                   const std::vector<int>& units, const SamplePattern& pattern, int x, int y,
                   const dvec3& p, int centre, std::vector<int>& counters, PixelCounts& pc) {
  const int n = pattern.size();
  counters.assign(static_cast<size_t>(n), centre);
  std::vector<glm::dvec2> points(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k)
    points[static_cast<size_t>(k)] = pattern.pointAt(k, x, y);
  const shaders::DcsFrameT<double> frame = shaders::dcsFrame(light, p);
  for (const DcsEdge& e : edges) {
    bool inside = true;
    for (const WedgePlane& plane : e.wedge.planes)
      inside = inside && plane.distance(p) <= 0.0;
    if (!inside) continue;
    const int w = e.faces.weight(p) * units[static_cast<size_t>(e.object)];
    if (w == 0) continue;
    const shaders::DcsEdge2D<double> proj = shaders::projectEdgeFrom(light, frame, p, e.a, e.b);
    const int side = shaders::edgeSign(frame, proj);
    if (!proj.visible || side == 0) continue;
    ++pc.terms;
    for (int k = 0; k < n; ++k)
      if (shaders::coversSample(proj, points[static_cast<size_t>(k)]))
        counters[static_cast<size_t>(k)] += side * w;
  }
  for (const int c : counters)
    pc.negative += c < 0;
}

// The visible share of the samples, or of their emission weights, each
// sample seen 1 - Sat(D) of the way (in opacity units).
double visibility(const SamplePattern& pattern, const shaders::EmissionGrid<double>* grid,
                  int levels, int x, int y, const std::vector<int>& counters) {
  double visible = 0.0, total = 0.0;
  for (int k = 0; k < pattern.size(); ++k) {
    const double w = grid != nullptr ? emissionDensity(*grid, pattern.pointAt(k, x, y)) : 1.0;
    total += w;
    const int units = std::clamp(counters[static_cast<size_t>(k)], 0, levels);
    visible += w * (static_cast<double>(levels - units) / levels);
  }
  return total > 0.0 ? visible / total : 1.0;
}

// The shading normal at p on triangle t of object o, as the shading pass
// interpolates it: the corners' normals at p's barycentrics, normalised,
// turned towards the eye on a back face.
dvec3 shadingNormal(const VisibilityPass& pass, int object, int triangle, const dvec3& p) {
  const auto& corners = pass.geometry.objects[static_cast<size_t>(object)].corners;
  const size_t c0 = 3 * static_cast<size_t>(triangle);
  const dvec3 a(corners[c0].world), b(corners[c0 + 1].world), c(corners[c0 + 2].world);
  const dvec3 n = glm::cross(b - a, c - a);
  const double area = glm::dot(n, n);
  const double wb = glm::dot(glm::cross(p - a, c - a), n) / area;
  const double wc = glm::dot(glm::cross(b - a, p - a), n) / area;
  dvec3 s = glm::normalize((1.0 - wb - wc) * dvec3(corners[c0].normal) +
                           wb * dvec3(corners[c0 + 1].normal) + wc * dvec3(corners[c0 + 2].normal));
  if (glm::dot(n, pass.scene.camera.eye - a) < 0.0) s = -s;
  return s;
}

// Per-sample lighting (sample_lighting.hpp) in double: every sample's
// Blinn-Phong terms at p, seen 1 - Sat(D) of the way.
glm::dvec2 pixelDirectLight(const shaders::DcsLightT<double>& light, const SamplePattern& pattern,
                            const shaders::EmissionGrid<double>* grid, int levels, int x, int y,
                            const dvec3& lifted, const dvec3& p, const dvec3& n, const dvec3& eye,
                            int shininess, const std::vector<int>& counters) {
  const shaders::DcsFrameT<double> frame = shaders::dcsFrame(light, lifted);
  const dvec3 e = glm::normalize(eye - p);
  double total = 0.0;
  for (int k = 0; k < pattern.size(); ++k)
    total += grid != nullptr ? emissionDensity(*grid, pattern.pointAt(k, x, y)) : 1.0;
  shaders::SampleShade<double> shade;
  for (int k = 0; k < pattern.size() && total > 0.0; ++k) {
    const glm::dvec2 q = pattern.pointAt(k, x, y);
    const double w = grid != nullptr ? emissionDensity(*grid, q) : 1.0;
    const int units = std::clamp(counters[static_cast<size_t>(k)], 0, levels);
    shaders::addSampleLight(shaders::dcsSampleWorldPoint(light, frame, q), p, n, e, shininess,
                            w * (static_cast<double>(levels - units) / levels) / total, shade);
  }
  return {shade.diffuse, shade.specular};
}

// The interleave filter in double over the receivers' lifted points.
void filterInterleaved(VisibilityPass& pass, const std::vector<dvec3>& points,
                       const std::vector<double>& values) {
  const int w = pass.visibility.width(), h = pass.visibility.height();
  const shaders::InterleaveWindow<double> window = interleaveWindow<double>(pass.scene, h);
  auto at = [&](int x, int y, dvec3& p, double& v) {
    if (x < 0 || y < 0 || x >= w || y >= h) return false;
    const size_t i = static_cast<size_t>(y) * w + x;
    if (values[i] < 0.0) return false;
    p = points[i];
    v = values[i];
    return true;
  };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      if (values[i] < 0.0) continue;
      const auto out = static_cast<float>(window.filtered(x, y, points[i], values[i], at));
      std::memcpy(pass.visibility.row(y) + 4 * x, &out, 4);
    }
  }
}

}  // namespace

void dcs08ExactTwin(VisibilityPass& pass, const SamplePattern& pattern, const OpacityUnits& opacity,
                    const DcsTwinOptions& options) {
  PassScope scope(pass.log, "exact twin (double, per pixel)");
  const Light& scene_light = pass.scene.lights[static_cast<size_t>(pass.light)];
  const shaders::DcsLightT<double> light = dcsLight<double>(scene_light);
  DcsEdgeStats stats;
  const std::vector<DcsEdge> edges = dcsEdges(pass, softShadowLight(scene_light),
                                              receiverBounds(pass.scene), options.wedges, stats);
  const VolumeQuads quads = centreQuads(pass, scene_light.center, opacity.units);
  const std::unique_ptr<shaders::EmissionGrid<double>> grid =
      hasEmission(scene_light)
          ? std::make_unique<shaders::EmissionGrid<double>>(emissionGrid(scene_light))
          : nullptr;
  const SurfaceIds ids = surfaceIds(pass.device, pass.framebuffer, pass.geometry);
  const int w = pass.visibility.width(), h = pass.visibility.height();
  const Mat4 inv = inverse(pass.geometry.view_projection);
  const dvec3 eye = pass.scene.camera.eye;
  std::atomic<uint64_t> pixels{0}, terms{0}, negative{0};
  raster::ColorSurface* direct = nullptr;
  if (options.per_sample) {
    *pass.direct = std::make_unique<raster::ColorSurface>(w, h, raster::ColorFormat::RGBA32F);
    direct = pass.direct->get();
    direct->clearColor(glm::vec4(0.0f));
  }
  // Each receiver's lifted point and V in double, for the interleave filter.
  std::vector<dvec3> points(static_cast<size_t>(w) * h);
  std::vector<double> values(points.size(), -1.0);
  // Pixels are independent: any thread count gives the same bits.
  tbb::task_arena arena(pass.device.threads());
  arena.execute([&] {
    tbb::parallel_for(0, h, [&](int y) {
      std::vector<int> counters;
      PixelCounts pc;
      uint64_t row_pixels = 0;
      for (int x = 0; x < w; ++x) {
        const std::optional<dvec3> point = exactReceiverPoint(pass.scene, ids, inv, x, y);
        if (!point) continue;
        const dvec3 lifted = liftedPoint(*point, eye, options.lift);
        pixelCounters(light, edges, opacity.units, pattern, x, y, lifted,
                      volumeCount(quads, eye, lifted), counters, pc);
        const double v = visibility(pattern, grid.get(), opacity.levels, x, y, counters);
        points[static_cast<size_t>(y) * w + x] = lifted;
        values[static_cast<size_t>(y) * w + x] = v;
        const auto out = static_cast<float>(v);
        std::memcpy(pass.visibility.row(y) + 4 * x, &out, 4);
        if (direct != nullptr) {
          const size_t i = static_cast<size_t>(y) * w + x;
          const int object = ids.object[i];
          const glm::dvec2 d = pixelDirectLight(
              light, pattern, grid.get(), opacity.levels, x, y, lifted, *point,
              shadingNormal(pass, object, ids.triangle[i], *point), eye,
              pass.scene.objects[static_cast<size_t>(object)].material.shininess, counters);
          const glm::vec4 texel(static_cast<float>(d.x), static_cast<float>(d.y), 0.0f, 1.0f);
          std::memcpy(direct->row(y) + 16 * x, &texel, 16);
        }
        ++row_pixels;
      }
      pixels += row_pixels;
      terms += pc.terms;
      negative += pc.negative;
    });
  });
  if (options.interleave) filterInterleaved(pass, points, values);
  countOpacityUnits(pass.log, opacity);
  pass.log.count("twin_pixels", pixels.load());
  pass.log.count("potential_silhouette_edges", stats.potential);
  pass.log.count("radial_edges_dropped", stats.dropped_radial);
  pass.log.count("twin_edge_terms", terms.load());
  pass.log.count("twin_negative_counters", negative.load());
  if (direct != nullptr) {
    pass.log.noteBuffer("direct light (diffuse, specular)", *direct);
    scope.end({{"V", &pass.visibility, nullptr}, {"direct", direct, nullptr}});
    return;
  }
  scope.end({{"V", &pass.visibility, nullptr}});
}

}  // namespace pipeline
