#include "raster/setup_triangle.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

#include "raster/fixed_point.hpp"
#include "raster/limits.hpp"

namespace raster {
namespace {

int64_t floorDiv(int64_t a, int64_t b) {
  const int64_t q = a / b;
  return (a % b != 0 && ((a < 0) != (b < 0))) ? q - 1 : q;
}

// First pixel index whose centre is >= fixed coordinate v, last one <= v.
int64_t firstPixelAtOrAfter(int64_t v) {
  return -floorDiv(kSubPixelHalf - v, kSubPixelOne);
}
int64_t lastPixelAtOrBefore(int64_t v) {
  return floorDiv(v - kSubPixelHalf, kSubPixelOne);
}

EdgeFunction makeEdge(const WindowVertex& p, const WindowVertex& q) {
  // Edge p -> q with the interior on its right on screen (area2 > 0).
  const int64_t dx = q.x - p.x, dy = q.y - p.y;
  EdgeFunction e;
  e.a = -dy;
  e.b = dx;
  e.c = dy * p.x - dx * p.y;
  const bool top_left = dy < 0 || (dy == 0 && dx > 0);
  e.bias = top_left ? 0 : -1;
  return e;
}

// D3D11 15.10: the "minimum representable value > 0" unit r of the bias.
float biasUnit(const WindowTransform& t, float zmax) {
  if (t.depth_format == DepthFormat::D24_UNORM_S8_UINT) return 1.0f / 16777216.0f;  // 2^-24
  int exponent = static_cast<int>((std::bit_cast<uint32_t>(zmax) >> 23) & 0xff) - 127;
  exponent = std::max(exponent, -126);
  return std::ldexp(1.0f, exponent - 23);  // exact power of two
}

}  // namespace

int64_t signedArea2(const WindowVertex& v0, const WindowVertex& v1, const WindowVertex& v2) {
  return (v1.x - v0.x) * (v2.y - v0.y) - (v1.y - v0.y) * (v2.x - v0.x);
}

SetupResult setupTriangle(const WindowVertex (&in)[3], bool polygon_positive, bool front_facing,
                          int varying_count, const WindowTransform& t, Plane<float>& arena,
                          SetupTriangle& out) {
  int64_t area2 = signedArea2(in[0], in[1], in[2]);
  if (area2 == 0 || (area2 > 0) != polygon_positive) return SetupResult::Degenerate;
  // Order the vertices so that area2 > 0 (interior on the right of each edge).
  const WindowVertex* v[3] = {&in[0], &in[1], &in[2]};
  if (area2 < 0) {
    std::swap(v[1], v[2]);
    area2 = -area2;
  }

  out.edge[0] = makeEdge(*v[1], *v[2]);
  out.edge[1] = makeEdge(*v[2], *v[0]);
  out.edge[2] = makeEdge(*v[0], *v[1]);

  const int64_t fx0 = std::min({v[0]->x, v[1]->x, v[2]->x});
  const int64_t fx1 = std::max({v[0]->x, v[1]->x, v[2]->x});
  const int64_t fy0 = std::min({v[0]->y, v[1]->y, v[2]->y});
  const int64_t fy1 = std::max({v[0]->y, v[1]->y, v[2]->y});
  const int64_t px0 = std::max<int64_t>(firstPixelAtOrAfter(fx0), t.area_x0);
  const int64_t py0 = std::max<int64_t>(firstPixelAtOrAfter(fy0), t.area_y0);
  const int64_t px1 = std::min<int64_t>(lastPixelAtOrBefore(fx1), t.area_x1 - 1);
  const int64_t py1 = std::min<int64_t>(lastPixelAtOrBefore(fy1), t.area_y1 - 1);
  if (px0 > px1 || py0 > py1) return SetupResult::Empty;
  out.min_x = static_cast<int>(px0);
  out.min_y = static_cast<int>(py0);
  out.max_x = static_cast<int>(px1);
  out.max_y = static_cast<int>(py1);

  out.inv_area2 = 1.0 / static_cast<double>(area2);
  out.z0 = v[0]->z;
  out.dz1 = static_cast<double>(v[1]->z) - static_cast<double>(v[0]->z);
  out.dz2 = static_cast<double>(v[2]->z) - static_cast<double>(v[0]->z);
  out.zmin = std::min({v[0]->z, v[1]->z, v[2]->z});
  out.zmax = std::max({v[0]->z, v[1]->z, v[2]->z});
  out.front_facing = front_facing;

  out.bias = 0.0f;
  if (t.has_depth && (t.depth_bias != 0 || t.slope_scaled_depth_bias != 0.0f)) {
    // Depth gradient per pixel, from the snapped plane (see docs/precision.md).
    const double ya = static_cast<double>(v[2]->y - v[0]->y),
                 yb = static_cast<double>(v[1]->y - v[0]->y);
    const double xa = static_cast<double>(v[0]->x - v[2]->x),
                 xb = static_cast<double>(v[1]->x - v[0]->x);
    const double one = static_cast<double>(kSubPixelOne);
    const float dzdx = static_cast<float>((out.dz1 * ya - out.dz2 * yb) * out.inv_area2 * one);
    const float dzdy = static_cast<float>((out.dz1 * xa + out.dz2 * xb) * out.inv_area2 * one);
    const float max_slope = std::max(std::fabs(dzdx), std::fabs(dzdy));
    float bias = static_cast<float>(t.depth_bias) * biasUnit(t, out.zmax) +
                 t.slope_scaled_depth_bias * max_slope;
    if (t.depth_bias_clamp > 0.0f) bias = std::min(t.depth_bias_clamp, bias);
    if (t.depth_bias_clamp < 0.0f) bias = std::max(t.depth_bias_clamp, bias);
    out.bias = bias;
  }

  for (int k = 0; k < 3; ++k)
    out.inv_w[k] = v[k]->inv_w;
  out.varyings = static_cast<uint32_t>(arena.size());
  if (varying_count > 0) {
    const float* a0 = v[0]->varyings;
    const float* a1 = v[1]->varyings;
    const float* a2 = v[2]->varyings;
    for (int i = 0; i < varying_count; ++i)
      arena.push_back(a0[i]);
    for (int i = 0; i < varying_count; ++i)
      arena.push_back(a1[i] - a0[i]);
    for (int i = 0; i < varying_count; ++i)
      arena.push_back(a2[i] - a0[i]);
  }
  return SetupResult::Ok;
}

}  // namespace raster
