#include "pipeline/mesh/procedural_meshes.hpp"

#include <cmath>
#include <map>

#include <glm/geometric.hpp>

#include "pipeline/geometry/deterministic_math.hpp"

namespace pipeline {
namespace {

uint32_t add(TriangleMesh& m, glm::dvec3 p) {
  m.positions.emplace_back(p);
  return static_cast<uint32_t>(m.positions.size() - 1);
}

SinCos angle(int i, int n) {
  return deterministicSinCos(2.0 * kPi * i / n);
}

}  // namespace

TriangleMesh makeCylinder(double radius, double height, int segments) {
  TriangleMesh m;
  const uint32_t bottom = add(m, {0, 0, 0}), top = add(m, {0, height, 0});
  for (int i = 0; i < segments; ++i) {
    const SinCos a = angle(i, segments);
    add(m, {radius * a.cos, 0, -radius * a.sin});
    add(m, {radius * a.cos, height, -radius * a.sin});
  }
  for (int i = 0; i < segments; ++i) {
    const uint32_t b0 = 2 + 2 * i, t0 = b0 + 1;
    const uint32_t b1 = 2 + 2 * ((i + 1) % segments), t1 = b1 + 1;
    // Angle grows counter-clockwise seen from +y.
    m.triangles.push_back({b0, b1, t1});
    m.triangles.push_back({b0, t1, t0});
    m.triangles.push_back({top, t0, t1});
    m.triangles.push_back({bottom, b1, b0});
  }
  return m;
}

TriangleMesh makeIcosphere(int subdivisions) {
  TriangleMesh m;
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  const glm::dvec3 v[12] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                            {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                            {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<glm::dvec3> pos;
  for (const glm::dvec3& p : v)
    pos.push_back(glm::normalize(p));
  std::vector<std::array<uint32_t, 3>> faces = {
      {0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
    auto midpoint = [&](uint32_t a, uint32_t b) {
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      const auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      pos.push_back(glm::normalize((pos[a] + pos[b]) * 0.5));
      const uint32_t id = static_cast<uint32_t>(pos.size() - 1);
      mid.emplace(key, id);
      return id;
    };
    std::vector<std::array<uint32_t, 3>> next;
    for (const auto& f : faces) {
      const uint32_t a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
      next.push_back({f[0], a, c});
      next.push_back({f[1], b, a});
      next.push_back({f[2], c, b});
      next.push_back({a, b, c});
    }
    faces = std::move(next);
  }
  for (const glm::dvec3& p : pos)
    m.positions.emplace_back(p);
  m.triangles = faces;
  return m;
}

TriangleMesh makeBox(double sx, double sy, double sz) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    add(m, {(i & 1) ? sx : -sx, (i & 2) ? sy : -sy, (i & 4) ? sz : -sz});
  // Two triangles per face, counter-clockwise seen from outside.
  const uint32_t quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& q : quads) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  return m;
}

TriangleMesh makeTorus(double ring_radius, double tube_radius, int ring_segments,
                       int tube_segments) {
  TriangleMesh m;
  for (int i = 0; i < ring_segments; ++i) {
    const SinCos u = angle(i, ring_segments);
    for (int j = 0; j < tube_segments; ++j) {
      const SinCos v = angle(j, tube_segments);
      const double r = ring_radius + tube_radius * v.cos;
      add(m, {r * u.cos, tube_radius * v.sin, -r * u.sin});
    }
  }
  auto id = [&](int i, int j) {
    return static_cast<uint32_t>((i % ring_segments) * tube_segments + (j % tube_segments));
  };
  for (int i = 0; i < ring_segments; ++i) {
    for (int j = 0; j < tube_segments; ++j) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return m;
}

TriangleMesh makeAcutePrism(double degrees, double length, double thickness) {
  const SinCos half = deterministicSinCos(degreesToRadians(degrees / 2.0));
  const double w = length * half.sin / half.cos;  // half-width at the far end
  TriangleMesh m;
  const double y0 = -thickness / 2.0, y1 = thickness / 2.0;
  const glm::dvec3 base[3] = {{0, 0, 0}, {length, 0, w}, {length, 0, -w}};
  for (const glm::dvec3& p : base)
    add(m, {p.x, y0, p.z});
  for (const glm::dvec3& p : base)
    add(m, {p.x, y1, p.z});
  m.triangles = {{0, 2, 1}, {3, 4, 5},  // bottom, top
                 {0, 1, 4}, {0, 4, 3}, {1, 2, 5}, {1, 5, 4}, {2, 0, 3}, {2, 3, 5}};
  return m;
}

TriangleMesh makeTerrain(int cells, double size, double amplitude, int octaves, uint64_t seed) {
  // Value noise on integer lattices: a hash per lattice point, smoothstep blend.
  auto lattice = [seed](int64_t x, int64_t z, int octave) {
    uint64_t h = seed ^ (static_cast<uint64_t>(x) * 0x9E3779B97F4A7C15ull) ^
                 (static_cast<uint64_t>(z) * 0xC2B2AE3D27D4EB4Full) ^
                 (static_cast<uint64_t>(octave) * 0x165667B19E3779F9ull);
    h ^= h >> 33;
    h *= 0xFF51AFD7ED558CCDull;
    h ^= h >> 33;
    h *= 0xC4CEB9FE1A85EC53ull;
    h ^= h >> 33;
    return static_cast<double>(h >> 11) / 9007199254740992.0 * 2.0 - 1.0;  // [-1, 1)
  };
  auto noise = [&](double x, double z, int octave) {
    const double fx = std::floor(x), fz = std::floor(z);
    const int64_t ix = static_cast<int64_t>(fx), iz = static_cast<int64_t>(fz);
    const double tx = x - fx, tz = z - fz;
    const double sx = tx * tx * (3.0 - 2.0 * tx), sz = tz * tz * (3.0 - 2.0 * tz);
    const double a = lattice(ix, iz, octave), b = lattice(ix + 1, iz, octave);
    const double c = lattice(ix, iz + 1, octave), d = lattice(ix + 1, iz + 1, octave);
    return (a + (b - a) * sx) + ((c + (d - c) * sx) - (a + (b - a) * sx)) * sz;
  };
  TriangleMesh m;
  for (int j = 0; j <= cells; ++j) {
    for (int i = 0; i <= cells; ++i) {
      const double x = size * (static_cast<double>(i) / cells - 0.5);
      const double z = size * (static_cast<double>(j) / cells - 0.5);
      double h = 0.0, amp = amplitude, freq = 4.0 / size;
      for (int o = 0; o < octaves; ++o) {
        h += amp * noise(x * freq, z * freq, o);
        amp *= 0.5;
        freq *= 2.0;
      }
      add(m, {x, h, z});
    }
  }
  const auto id = [cells](int i, int j) { return static_cast<uint32_t>(j * (cells + 1) + i); };
  for (int j = 0; j < cells; ++j) {
    for (int i = 0; i < cells; ++i) {
      // Counter-clockwise seen from +y (x right, z towards the viewer).
      m.triangles.push_back({id(i, j), id(i, j + 1), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i + 1, j)});
    }
  }
  return m;
}

TriangleMesh weldExact(const TriangleMesh& mesh) {
  const std::vector<uint32_t> weld = weldByPosition(mesh);
  std::vector<uint32_t> remap(mesh.positions.size(), UINT32_MAX);
  TriangleMesh out;
  for (const auto& t : mesh.triangles) {
    std::array<uint32_t, 3> nt;
    for (int k = 0; k < 3; ++k) {
      const uint32_t w = weld[t[k]];
      if (remap[w] == UINT32_MAX) {
        remap[w] = static_cast<uint32_t>(out.positions.size());
        out.positions.push_back(mesh.positions[w]);
      }
      nt[k] = remap[w];
    }
    out.triangles.push_back(nt);
  }
  return out;
}

}  // namespace pipeline
