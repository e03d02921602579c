#include "pipeline/geometry/light_samples.hpp"

#include <cmath>

#include <glm/geometric.hpp>

#include "pipeline/geometry/deterministic_math.hpp"
#include "pipeline/scene/input_error.hpp"

namespace pipeline {

std::vector<glm::dvec2> stratifiedSamples(int n, uint64_t seed, bool jitter) {
  int k = 0;
  while ((k + 1) * (k + 1) <= n)
    ++k;
  if (n < 1 || n > 65536 || k * k != n) {
    throw InputError("samples: " + std::to_string(n) + " is not a perfect square in [1, 65536]");
  }
  return stratifiedGrid(n, seed, jitter);
}

std::vector<glm::dvec2> stratifiedGrid(int n, uint64_t seed, bool jitter) {
  if (n < 1 || n > 65536)
    throw InputError("samples: " + std::to_string(n) + " is not in [1, 65536]");
  int rows = 1;
  for (int r = 1; r * r <= n; ++r)
    if (n % r == 0) rows = r;
  const int cols = n / rows;
  // PCG32 (O'Neill), the stream of `seed`.
  uint64_t state = seed * 6364136223846793005ull + 1442695040888963407ull;
  auto next = [&]() {
    const uint64_t old = state;
    state = old * 6364136223846793005ull + 1442695040888963407ull;
    const uint32_t xorshifted = static_cast<uint32_t>(((old >> 18u) ^ old) >> 27u);
    const uint32_t rot = static_cast<uint32_t>(old >> 59u);
    const uint32_t r = (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
    return static_cast<double>(r) / 4294967296.0;  // [0, 1)
  };
  std::vector<glm::dvec2> out;
  out.reserve(n);
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < cols; ++i) {
      const double a = jitter ? next() : 0.5, b = jitter ? next() : 0.5;
      out.emplace_back((i + a) / cols, (j + b) / rows);
    }
  }
  return out;
}

void orthonormalFrame(const glm::dvec3& n, glm::dvec3& t, glm::dvec3& b) {
  const double sign = n.z >= 0.0 ? 1.0 : -1.0;
  const double a = -1.0 / (sign + n.z);
  const double c = n.x * n.y * a;
  t = {1.0 + sign * n.x * n.x * a, sign * c, -sign * n.x};
  b = {c, sign + n.y * n.y * a, -n.y};
}

DiskSample concentricDisk(const glm::dvec2& u) {
  const double sx = 2.0 * u.x - 1.0, sy = 2.0 * u.y - 1.0;
  double r = 0.0, theta = 0.0;
  if (sx != 0.0 || sy != 0.0) {
    if (std::fabs(sx) > std::fabs(sy)) {
      r = sx;
      theta = (kPi / 4.0) * (sy / sx);
    } else {
      r = sy;
      theta = kPi / 2.0 - (kPi / 4.0) * (sx / sy);
    }
  }
  const SinCos sc = deterministicSinCos(theta);
  return {r, sc.cos, sc.sin};
}

DiskFrame diskFrameFacing(const Light& light, const glm::dvec3& p) {
  glm::dvec3 n = p - light.center;
  const double len = glm::length(n);
  n = len > 0.0 ? n / len : glm::dvec3(0.0, 1.0, 0.0);
  DiskFrame f;
  orthonormalFrame(n, f.t, f.b);
  return f;
}

glm::dvec3 diskPoint(const Light& light, const DiskFrame& f, const DiskSample& d) {
  return light.center + light.radius * d.r * (d.cos * f.t + d.sin * f.b);
}

glm::dvec3 lightSamplePoint(const Light& light, const glm::dvec3& p, const glm::dvec2& u) {
  if (light.type == LightType::Rect) {
    return light.center + (2.0 * u.x - 1.0) * light.half_u + (2.0 * u.y - 1.0) * light.half_v;
  }
  if (light.radius == 0.0) return light.center;
  if (light.type == LightType::Disk) {
    const DiskSample d = concentricDisk(u);
    return light.center + d.r * (d.cos * light.half_u + d.sin * light.half_v);
  }
  return diskPoint(light, diskFrameFacing(light, p), concentricDisk(u));
}

glm::dvec3 receiversCentre(const Scene& scene) {
  glm::dvec3 lo(1e300), hi(-1e300);
  for (const SceneObject& o : scene.objects) {
    if (!o.receives) continue;
    for (const glm::vec3& p : o.mesh.positions) {
      lo = glm::min(lo, glm::dvec3(p));
      hi = glm::max(hi, glm::dvec3(p));
    }
  }
  return lo.x <= hi.x ? (lo + hi) * 0.5 : glm::dvec3(0.0);
}

std::vector<glm::dvec3> fixedLightSamples(const Scene& scene, const Light& light,
                                          const std::vector<glm::dvec2>& unit) {
  const glm::dvec3 facing = receiversCentre(scene);
  std::vector<glm::dvec3> points;
  points.reserve(unit.size());
  for (const glm::dvec2& u : unit)
    points.push_back(lightSamplePoint(light, facing, u));
  return points;
}

double sphereRadius(const Light& light) {
  if (light.type != LightType::Rect) return light.radius;
  const double area = 4.0 * glm::length(glm::cross(light.half_u, light.half_v));
  return std::sqrt(area / kPi);
}

}  // namespace pipeline
