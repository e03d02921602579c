#include "pipeline/techniques/ssv03/ssv03_exact.hpp"

#include <algorithm>
#include <atomic>
#include <cstring>
#include <optional>

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>
#include <glm/geometric.hpp>

#include "pipeline/frame/pass_log.hpp"
#include "pipeline/geometry/deterministic_math.hpp"
#include "pipeline/geometry/silhouettes.hpp"
#include "pipeline/geometry/volume_counts.hpp"
#include "pipeline/geometry/wedge_bounds.hpp"
#include "pipeline/passes/surface_ids.hpp"
#include "pipeline/scene/camera.hpp"
#include "shaders_cpp/ssv03/edge_coverage.hpp"

namespace pipeline {
namespace {

using glm::dvec3;

// Volumes and wedges evaluated together: every caster's (summed) or one
// silhouette loop's (the overlap approximation; its loops counted z-pass,
// the eye's own count left out, as the emulated passes do).
struct VolumeSet {
  VolumeQuads quads;
  std::vector<SoftShadowWedge> wedges;
};

double exactAtan2(double y, double x) {
  return deterministicAtan2(y, x);
}

// The edge's term at p in double: the exact area (or emission) beyond the
// projected edge, never a table; 0 where it is not a number in [0, 1] (the
// emulated program's guard).
double edgeTerm(const SsvLightPart& part, const dvec3& p, const SoftShadowWedge& w) {
  const SoftShadowLight& l = part.light;
  const shaders::ProjectedEdge<double> e =
      l.rect ? shaders::projectToRectLight(p, l.center, glm::normalize(l.half_u),
                                           glm::normalize(l.half_v), glm::length(l.half_u),
                                           glm::length(l.half_v), w.e0, w.e1)
             : shaders::projectToSphereLight(p, l.center, l.radius, w.e0, w.e1);
  if (!e.visible) return 0.0;
  const double term = part.emission != nullptr
                          ? shaders::texturedSquareBeyondFraction(*part.emission, e)
                      : l.rect ? shaders::squareBeyondFraction(e)
                               : shaders::diskBeyondFraction(e, exactAtan2);
  return term >= 0.0 && term <= 1.0 ? term : 0.0;
}

// The inner halves' terms less the outer halves' at p: a point is in a half
// when the wedge's planes and the quad's (flipped for the outer) hold it.
double signedTerms(const SsvLightPart& part, const VolumeSet& set, const dvec3& p,
                   uint64_t& terms) {
  double sum = 0.0;
  for (const SoftShadowWedge& w : set.wedges) {
    bool inside = true;
    for (const WedgePlane& plane : w.planes)
      inside = inside && plane.distance(p) <= 0.0;
    if (!inside) continue;
    const double q = w.quad.distance(p);
    const double term = edgeTerm(part, p, w);
    ++terms;
    if (q <= 0.0) sum += term;  // inside the volume: the inner half
    if (q >= 0.0) sum -= term;
  }
  return sum;
}

// What a clamp of V changed, as the emulated resolve counts it.
struct ClampTally {
  uint64_t below = 0, above = 0, not_finite = 0;
  double clamp(double v) {
    below += v < 0.0 ? 1 : 0;
    above += v > 1.0 ? 1 : 0;
    not_finite += std::isfinite(v) ? 0 : 1;
    return std::clamp(v, 0.0, 1.0);
  }
  // A loop's cover: past 1 is a V below 0, below 0 a V above 1.
  double clampCover(double cover) {
    below += cover > 1.0 ? 1 : 0;
    above += cover < 0.0 ? 1 : 0;
    not_finite += std::isfinite(cover) ? 0 : 1;
    return std::clamp(cover, 0.0, 1.0);
  }
};

// Summed: the final clamp is tallied; approximate: each loop's cover clamp.
double partVisibility(const SsvLightPart& part, const std::vector<VolumeSet>& sets,
                      bool approximate, const dvec3& eye, const dvec3& p, uint64_t& terms,
                      ClampTally& tally) {
  if (!approximate) {
    const VolumeSet& all = sets.front();
    return tally.clamp(1.0 - volumeCount(all.quads, eye, p) + signedTerms(part, all, p, terms));
  }
  double total = 0.0;
  for (const VolumeSet& loop : sets) {
    const double cover =
        tally.clampCover(volumeCount(loop.quads, eye, p) - signedTerms(part, loop, p, terms));
    total = std::min(std::max(total, cover) + 0.5 * std::min(total, cover), 1.0);
  }
  return 1.0 - total;
}

// Every caster's volumes and wedges for one light part: one set (summed) or
// one per silhouette loop (approximate).
std::vector<VolumeSet> volumeSets(VisibilityPass& pass, const SsvLightPart& part,
                                  const SsvTwinOptions& options, SoftShadowWedgeStats& stats) {
  const SoftShadowLight& light = part.light;
  const WedgeBounds bounds =
      options.receiver_bounds ? receiverBounds(pass.scene) : wedgeBounds(pass.scene, light.center);
  const dvec3 eye = pass.scene.camera.eye;
  // Far enough that every quad ends beyond the bounds, the eye and the light.
  const double far = 4.0 * (glm::length(bounds.hi - bounds.lo) + glm::length(eye - light.center) +
                            glm::length(bounds.lo - light.center) + 1.0);
  std::vector<VolumeSet> sets;
  if (!options.approximate_overlap)
    sets.emplace_back().quads.eye_count = volumesHoldingEye(pass.scene, eye, light.center);
  for (size_t i = 0; i < pass.scene.objects.size(); ++i) {
    if (!pass.scene.objects[i].casts) continue;
    const TriangleMesh& mesh = pass.scene.objects[i].mesh;
    const std::vector<SilhouetteEdge> sil =
        silhouetteEdges(pass.geometry.objects[i].adjacency, trianglesFacing(mesh, light.center));
    std::vector<std::vector<SilhouetteEdge>> groups;
    if (options.approximate_overlap) {
      groups = silhouetteLoops(sil);
    } else {
      groups.push_back(sil);
    }
    for (const std::vector<SilhouetteEdge>& edges : groups) {
      VolumeSet& set = options.approximate_overlap ? sets.emplace_back() : sets.front();
      addSilhouetteQuads(mesh, edges, light.center, far, set.quads);
      SoftShadowWedgeStats st;
      std::vector<SoftShadowWedge> more =
          buildSoftShadowWedges(mesh, edges, light, bounds, eye, options.wedges, &st);
      set.wedges.insert(set.wedges.end(), std::make_move_iterator(more.begin()),
                        std::make_move_iterator(more.end()));
      stats.wedges += st.wedges;
    }
  }
  return sets;
}

}  // namespace

void ssv03ExactTwin(VisibilityPass& pass, const std::vector<SsvLightPart>& parts,
                    const SsvTwinOptions& options) {
  PassScope scope(pass.log, "exact twin (double, per pixel)");
  const SurfaceIds ids = surfaceIds(pass.device, pass.framebuffer, pass.geometry);
  std::vector<std::vector<VolumeSet>> sets;
  sets.reserve(parts.size());
  SoftShadowWedgeStats stats;
  for (const SsvLightPart& part : parts)
    sets.push_back(volumeSets(pass, part, options, stats));
  const int w = pass.visibility.width(), h = pass.visibility.height();
  const Mat4 inv = inverse(pass.geometry.view_projection);
  const dvec3 eye = pass.scene.camera.eye;
  std::atomic<uint64_t> pixels{0}, terms{0}, below{0}, above{0}, not_finite{0};
  // Pixels are independent: any thread count gives the same bits.
  tbb::task_arena arena(pass.device.threads());
  arena.execute([&] {
    tbb::parallel_for(0, h, [&](int y) {
      uint64_t row_pixels = 0, row_terms = 0;
      ClampTally tally;
      for (int x = 0; x < w; ++x) {
        const std::optional<dvec3> point = exactReceiverPoint(pass.scene, ids, inv, x, y);
        if (!point) continue;
        const dvec3 p = *point;
        double v = 0.0;
        for (size_t k = 0; k < parts.size(); ++k)
          v += parts[k].share * partVisibility(parts[k], sets[k], options.approximate_overlap, eye,
                                               p, row_terms, tally);
        const float out = static_cast<float>(v);
        std::memcpy(pass.visibility.row(y) + 4 * x, &out, 4);
        ++row_pixels;
      }
      pixels += row_pixels;
      terms += row_terms;
      below += tally.below;
      above += tally.above;
      not_finite += tally.not_finite;
    });
  });
  pass.log.count("twin_pixels", pixels.load());
  pass.log.count("twin_wedges", stats.wedges);
  pass.log.count("twin_terms", terms.load());
  pass.log.count("v_below_zero", below.load());
  pass.log.count("v_above_one", above.load());
  pass.log.count("v_not_finite", not_finite.load());
  scope.end({{"V", &pass.visibility, nullptr}});
}

}  // namespace pipeline
