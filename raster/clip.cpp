#include "raster/clip.hpp"

#include <algorithm>
#include <cstring>

namespace raster {
namespace {

// Smallest w kept: with the guard band planes, |x|, |y| <= G w, so the divide
// stays finite; this plane only removes the point w = 0 itself.
constexpr float kClipMinW = 1e-30f;

float planeDistance(int plane, const float* v, const ClipPlanes& p) {
  const float x = v[0], y = v[1], z = v[2], w = v[3];
  switch (plane) {
    case 0:
      return p.clip_depth == ClipDepth::NegativeOneToOne ? z + w : z;  // near
    case 1:
      return w - z;  // far
    case 2:
      return x - p.x_min * w;
    case 3:
      return p.x_max * w - x;
    case 4:
      return y - p.y_min * w;
    case 5:
      return p.y_max * w - y;
    default:
      return w - kClipMinW;
  }
}

}  // namespace

uint32_t clipOutcode(const float* v, const ClipPlanes& p) {
  uint32_t code = 0;
  for (int plane = p.depth_clamp ? 2 : 0; plane < kNumClipPlanes; ++plane) {
    // !(d >= 0) also classifies NaN as outside; callers drop NaN earlier.
    if (!(planeDistance(plane, v, p) >= 0.0f)) code |= 1u << plane;
  }
  return code;
}

int clipTriangle(const float* const in[3], uint32_t planes_mask, int stride,
                 const ClipPlanes& planes, float* out) {
  float buf[2][kMaxClippedVertices * (4 + kMaxVaryings)];
  float* src = buf[0];
  float* dst = buf[1];
  const size_t bytes = sizeof(float) * stride;
  for (int i = 0; i < 3; ++i)
    std::memcpy(src + i * stride, in[i], bytes);
  int n = 3;
  float dist[kMaxClippedVertices];

  for (int plane = 0; plane < kNumClipPlanes && n > 0; ++plane) {
    if (!(planes_mask & (1u << plane))) continue;
    for (int i = 0; i < n; ++i)
      dist[i] = planeDistance(plane, src + i * stride, planes);
    int m = 0;
    for (int i = 0; i < n; ++i) {
      const int j = i + 1 == n ? 0 : i + 1;
      const float* a = src + i * stride;
      const bool a_in = dist[i] >= 0.0f, b_in = dist[j] >= 0.0f;
      if (a_in) std::memcpy(dst + (m++) * stride, a, bytes);
      if (a_in != b_in) {
        const int k_in = a_in ? i : j, k_out = a_in ? j : i;
        const float* vi = src + k_in * stride;
        const float* vo = src + k_out * stride;
        const float t = dist[k_in] / (dist[k_in] - dist[k_out]);
        float* o = dst + (m++) * stride;
        for (int c = 0; c < stride; ++c)
          o[c] = vi[c] + t * (vo[c] - vi[c]);
      }
    }
    n = m;
    std::swap(src, dst);
  }
  if (n < 3) return 0;
  std::memcpy(out, src, bytes * n);
  return n;
}

}  // namespace raster
