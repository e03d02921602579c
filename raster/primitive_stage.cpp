#include "raster/primitive_stage.hpp"

#include <cmath>

namespace raster {
namespace {

bool finiteVertex(const float* v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]) && std::isfinite(v[3]);
}

bool culled(CullMode cull, bool front) {
  return (cull == CullMode::Front && front) || (cull == CullMode::Back && !front);
}

}  // namespace

void runPrimitiveStage(std::span<const float> vertices, int stride,
                       std::span<const uint32_t> indices, const WindowTransform& t,
                       const ClipPlanes& planes, PrimitiveBatch& batch, TileBins& bins,
                       DrawCounters& c) {
  const int varying_count = stride - 4;
  float clipped[kMaxClippedVertices * (4 + kMaxVaryings)];
  WindowVertex win[kMaxClippedVertices];
  // Room for every triangle unclipped, at once: growing by doubling would
  // touch twice the memory, and fresh memory is what a first frame pays for.
  const size_t in = indices.size() / 3;
  batch.triangles.reserve(batch.triangles.size() + in);
  batch.varyings.reserve(batch.varyings.size() + in * 3 * static_cast<size_t>(varying_count));

  for (size_t i = 0; i + 2 < indices.size(); i += 3) {
    ++c.triangles_in;
    const float* v[3] = {&vertices[size_t{indices[i]} * stride],
                         &vertices[size_t{indices[i + 1]} * stride],
                         &vertices[size_t{indices[i + 2]} * stride]};
    if (!finiteVertex(v[0]) || !finiteVertex(v[1]) || !finiteVertex(v[2])) {
      ++c.triangles_nonfinite;
      continue;
    }
    const uint32_t o0 = clipOutcode(v[0], planes), o1 = clipOutcode(v[1], planes),
                   o2 = clipOutcode(v[2], planes);
    if (o0 & o1 & o2) {
      ++c.triangles_outside;
      continue;
    }
    int n = 3;
    if (o0 | o1 | o2) {
      ++c.triangles_clipped;
      n = clipTriangle(v, o0 | o1 | o2, stride, planes, clipped);
      for (int k = 0; k < n; ++k)
        win[k] = toWindow(clipped + k * stride, t);
    } else {
      for (int k = 0; k < 3; ++k)
        win[k] = toWindow(v[k], t);
    }
    if (n < 3) {
      ++c.triangles_outside;
      continue;
    }

    // Facing from the winding of the whole (clipped) polygon on screen.
    int64_t area2 = 0;
    for (int k = 1; k + 1 < n; ++k)
      area2 += signedArea2(win[0], win[k], win[k + 1]);
    if (area2 == 0) {
      ++c.triangles_degenerate;
      continue;
    }
    // area2 > 0 is clockwise on screen and in NDC.
    const bool front = (area2 < 0) == (t.front_face == FrontFace::CounterClockwise);
    if (culled(t.cull, front)) {
      ++c.triangles_culled;
      continue;
    }

    for (int k = 1; k + 1 < n; ++k) {
      const WindowVertex tri[3] = {win[0], win[k], win[k + 1]};
      SetupTriangle s;
      s.primitive = static_cast<uint32_t>(i / 3);
      const SetupResult r =
          setupTriangle(tri, area2 > 0, front, varying_count, t, batch.varyings, s);
      if (r == SetupResult::Degenerate) {
        ++c.triangles_degenerate;
      } else if (r == SetupResult::Empty) {
        ++c.triangles_outside;  // no sample of the render area inside its bounds
      } else {
        ++c.triangles_setup;
        bins.add(static_cast<uint32_t>(batch.triangles.size()), s);
        batch.triangles.push_back(s);
      }
    }
  }
}

}  // namespace raster
