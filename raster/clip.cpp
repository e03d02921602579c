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

// Clipping order: w > 0 first, so that the guard band planes clipped after
// it bound |x|, |y| by G w with w > 0 (for w < 0 they bound nothing).
constexpr int kClipOrder[kNumClipPlanes] = {6, 0, 1, 2, 3, 4, 5};

// A cut point whose t rounded to 1 is the outside vertex itself, outside by
// a hair (d(O) tiny against d(I)), and I + (O - I) can cancel a tiny w to
// 0. On the guard band and w planes that
// matters (x / w can blow up), so the point is put onto the plane there. On
// near and far it does not (the window depth is clamped to the depth range
// anyway) and the cut point stays as computed, so no depth bit changes.
void ontoPlane(int plane, float* v, const ClipPlanes& p) {
  float& x = v[0];
  float& y = v[1];
  float& w = v[3];
  // w > 0 was clipped first; I + (O - I) can cancel a w of 1e-30 to 0.
  if (plane >= 2) w = std::max(w, kClipMinW);
  switch (plane) {
    case 2:
      x = std::max(x, p.x_min * w);
      break;
    case 3:
      x = std::min(x, p.x_max * w);
      break;
    case 4:
      y = std::max(y, p.y_min * w);
      break;
    case 5:
      y = std::min(y, p.y_max * w);
      break;
    default:
      break;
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

  for (int k = 0; k < kNumClipPlanes && n > 0; ++k) {
    const int plane = kClipOrder[k];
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
        ontoPlane(plane, o, planes);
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
