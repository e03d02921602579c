#include "pipeline/techniques/wedge02/wedge02_exact.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <optional>

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>
#include <glm/geometric.hpp>

#include "pipeline/frame/pass_log.hpp"
#include "pipeline/geometry/silhouettes.hpp"
#include "pipeline/geometry/volume_counts.hpp"
#include "pipeline/geometry/wedge_bounds.hpp"
#include "pipeline/passes/surface_ids.hpp"
#include "pipeline/scene/camera.hpp"
#include "pipeline/techniques/wedge02/wedge_constants.hpp"

namespace pipeline {
namespace {

using glm::dvec3;

// Every caster's wedges as the double program's constants.
std::vector<shaders::WedgeConstantsT<double>> twinWedges(VisibilityPass& pass, const dvec3& c,
                                                         double r, const WedgeBounds& bounds,
                                                         const WedgeOptions& options) {
  std::vector<shaders::WedgeConstantsT<double>> out;
  const double eps = 1e-9 * glm::length(bounds.hi - bounds.lo);
  for (size_t i = 0; i < pass.scene.objects.size(); ++i) {
    if (!pass.scene.objects[i].casts) continue;
    WedgeStats st;
    for (const PenumbraWedge& w :
         buildPenumbraWedges(pass.scene.objects[i].mesh, pass.geometry.objects[i].adjacency, c, r,
                             bounds, options, &st)) {
      out.push_back(wedgeConstants<double>(w));
      out.back().eye_inside = insideWedge(w, pass.scene.camera.eye, eps);
    }
  }
  return out;
}

// The hard volumes from c, for umbra=hard.
VolumeQuads hardVolumes(VisibilityPass& pass, const dvec3& c, const WedgeBounds& bounds) {
  const dvec3 eye = pass.scene.camera.eye;
  const double far = 4.0 * (glm::length(bounds.hi - bounds.lo) + glm::length(eye - c) + 1.0);
  return casterVolumeQuads(
      pass.scene,
      [&](size_t i) -> const EdgeAdjacency& { return pass.geometry.objects[i].adjacency; }, eye, c,
      far);
}

}  // namespace

void wedge02ExactTwin(VisibilityPass& pass, const dvec3& c, double r,
                      const WedgeTwinOptions& options) {
  PassScope scope(pass.log, "exact twin (double, per pixel)");
  const SurfaceIds ids = surfaceIds(pass.device, pass.framebuffer, pass.geometry);
  const WedgeBounds bounds = wedgeBounds(pass.scene, c);
  const std::vector<shaders::WedgeConstantsT<double>> wedges =
      twinWedges(pass, c, r, bounds, options.geometry);
  const VolumeQuads hard = options.relative ? hardVolumes(pass, c, bounds) : VolumeQuads{};
  const shaders::WedgeRule<double> rule{1.0, options.smooth, options.skip_shared, options.relative,
                                        options.single_division};
  const int w = pass.visibility.width(), h = pass.visibility.height();
  const Mat4 inv = inverse(pass.geometry.view_projection);
  const dvec3 eye = pass.scene.camera.eye;
  std::atomic<uint64_t> pixels{0}, evaluated{0}, non_finite{0}, below{0}, above{0}, li_nan{0};
  // Pixels are independent: any thread count gives the same bits.
  tbb::task_arena arena(pass.device.threads());
  arena.execute([&] {
    tbb::parallel_for(0, h, [&](int y) {
      std::array<uint32_t, shaders::kWedgeCounts> n{};
      uint64_t row_pixels = 0, row_below = 0, row_above = 0, row_nan = 0;
      for (int x = 0; x < w; ++x) {
        const std::optional<dvec3> point = exactReceiverPoint(pass.scene, ids, inv, x, y);
        if (!point) continue;
        const dvec3 p = *point;
        const dvec3 dir = unproject(inv, x + 0.5, y + 0.5, 1.0, w, h) - eye;
        double li = !options.relative || volumeCount(hard, eye, p) == 0 ? 1.0 : 0.0;
        for (const shaders::WedgeConstantsT<double>& wedge : wedges) {
          const double value = shaders::wedgeValue(wedge, rule, eye, dir, p, n);
          if (std::isfinite(value)) {
            li += value;
          } else {
            ++n[shaders::kNonFinite];
          }
        }
        row_below += li < 0.0 ? 1 : 0;
        row_above += li > 1.0 ? 1 : 0;
        row_nan += std::isfinite(li) ? 0 : 1;
        const float v = static_cast<float>(std::clamp(li, 0.0, 1.0));
        std::memcpy(pass.visibility.row(y) + 4 * x, &v, 4);
        ++row_pixels;
      }
      pixels += row_pixels;
      below += row_below;
      above += row_above;
      li_nan += row_nan;
      evaluated += n[shaders::kEvaluated];
      non_finite += n[shaders::kNonFinite];
    });
  });
  pass.log.count("twin_pixels", pixels.load());
  pass.log.count("twin_wedges", wedges.size());
  pass.log.count("twin_eq3_evaluations", evaluated.load());
  pass.log.count("non_finite", non_finite.load());
  // What the final clamp changed, as the emulated resolve counts it.
  pass.log.count("li_below_zero", below.load());
  pass.log.count("li_above_k", above.load());
  pass.log.count("li_not_finite", li_nan.load());
  scope.end({{"V", &pass.visibility, nullptr}});
}

}  // namespace pipeline
