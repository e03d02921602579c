#include "pipeline/techniques/dcs08/dcs_tables.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <deque>
#include <mutex>

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include "shaders_cpp/dcs08/edge_samples.hpp"

namespace pipeline {
namespace {

void putTexel(raster::ColorSurface& s, int x, int y, const glm::vec4& v) {
  std::memcpy(s.row(y) + 16 * x, &v, 16);
}

// The samples strictly left of the ray along d, or beyond the line through q.
shaders::SampleMask leftOf(const SamplePattern& p, const glm::dvec2& d) {
  shaders::SampleMask m{};
  for (int k = 0; k < p.size(); ++k) {
    const glm::dvec2 s(p.points[static_cast<size_t>(k)]);
    if (d.x * s.y - d.y * s.x > 0.0) shaders::setSample(m, k);
  }
  return m;
}

shaders::SampleMask beyondLine(const SamplePattern& p, const glm::dvec2& q) {
  shaders::SampleMask m{};
  const double qq = q.x * q.x + q.y * q.y;
  if (qq == 0.0) return m;
  for (int k = 0; k < p.size(); ++k) {
    const glm::dvec2 s(p.points[static_cast<size_t>(k)]);
    if (s.x * q.x + s.y * q.y > qq) shaders::setSample(m, k);
  }
  return m;
}

template <class Body>
void parallelRows(int rows, int threads, const Body& body) {
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] { tbb::parallel_for(0, rows, body); });
}

}  // namespace

raster::ColorSurface sampleTexture(const SamplePattern& p) {
  const int n = p.size();
  if (!p.byte_positions) {
    raster::ColorSurface s((n + 1) / 2, 1, raster::ColorFormat::RGBA32F);
    s.clearColor(glm::vec4(0.0f));
    for (int k = 0; k < n; ++k) {
      glm::vec4 t = s.texel(k / 2, 0);
      t[2 * (k % 2)] = p.points[static_cast<size_t>(k)].x;
      t[2 * (k % 2) + 1] = p.points[static_cast<size_t>(k)].y;
      putTexel(s, k / 2, 0, t);
    }
    return s;
  }
  raster::ColorSurface s((n + 7) / 8, 1, raster::ColorFormat::RGBA32F);
  s.clearColor(glm::vec4(0.0f));
  for (int k = 0; k < n; ++k) {
    glm::vec4 t = s.texel(k / 8, 0);
    const int c = (k % 8) / 2, shift = 16 * (k % 2);
    const glm::vec2 q = p.points[static_cast<size_t>(k)];
    uint32_t bits = std::bit_cast<uint32_t>(t[c]);
    bits |= (shaders::coordinateByte(q.x) | shaders::coordinateByte(q.y) << 8) << shift;
    t[c] = std::bit_cast<float>(bits);
    putTexel(s, k / 8, 0, t);
  }
  return s;
}

raster::ColorSurface decorrelationTexture(const SamplePattern& p) {
  const int tile = std::max(p.tile, 1);
  raster::ColorSurface s(tile, tile, raster::ColorFormat::RGBA32F);
  s.clearColor(glm::vec4(1, 0, 0, 1));
  for (int y = 0; y < p.tile; ++y) {
    for (int x = 0; x < p.tile; ++x) {
      const int entry = y * p.tile + x;
      putTexel(s, x, y, p.transforms[static_cast<size_t>(entry)]);
    }
  }
  return s;
}

std::unique_ptr<EdgeLut> edgeLut(const SamplePattern& p, int sector_size, int line_size,
                                 int threads) {
  auto lut = std::make_unique<EdgeLut>();
  for (int f = 0; f < 6; ++f) {
    auto face = std::make_unique<raster::ColorSurface>(sector_size, sector_size,
                                                       raster::ColorFormat::RGBA32F);
    parallelRows(sector_size, threads, [&](int j) {
      for (int i = 0; i < sector_size; ++i) {
        const glm::dvec3 r = raster::cubeTexelDirection(f, i, j, sector_size);
        putTexel(*face, i, j, shaders::maskToTexel(leftOf(p, {r.x, r.y})));
      }
    });
    lut->sector_faces[static_cast<size_t>(f)] = std::move(face);
  }
  // The light's reach (1 for the disk, sqrt 2 for the square), or the
  // farthest stored sample when byte rounding or a rotation put one beyond.
  double reach = p.disk ? 1.0 : std::sqrt(2.0);
  for (const glm::vec2& q : p.points)
    reach = std::max(reach, std::sqrt(double(q.x) * q.x + double(q.y) * q.y) * (1.0 + 0x1p-20));
  lut->line_range = static_cast<float>(reach);
  lut->line = raster::ColorSurface(line_size, line_size, raster::ColorFormat::RGBA32F);
  const double range = lut->line_range;
  parallelRows(line_size, threads, [&](int j) {
    for (int i = 0; i < line_size; ++i) {
      const glm::dvec2 q(((i + 0.5) / line_size * 2.0 - 1.0) * range,
                         ((j + 0.5) / line_size * 2.0 - 1.0) * range);
      putTexel(lut->line, i, j, shaders::maskToTexel(beyondLine(p, q)));
    }
  });
  const auto& faces = lut->sector_faces;
  lut->sector = raster::Texture::cube({faces[0].get(), faces[1].get(), faces[2].get(),
                                       faces[3].get(), faces[4].get(), faces[5].get()});
  lut->line_texture = raster::Texture::tex2D(lut->line);
  return lut;
}

namespace {

// What a table depends on: the pattern's points (as stored), its kind, the sizes.
struct LutKey {
  bool disk = false;
  int sector = 0, line = 0;
  std::vector<glm::vec2> points;
  bool operator==(const LutKey&) const = default;
};

std::mutex& cacheMutex() {
  static std::mutex m;
  return m;
}
std::deque<std::pair<LutKey, std::shared_ptr<const EdgeLut>>>& cache() {
  static std::deque<std::pair<LutKey, std::shared_ptr<const EdgeLut>>> c;
  return c;
}

}  // namespace

std::shared_ptr<const EdgeLut> cachedEdgeLut(const SamplePattern& pattern, int sector_size,
                                             int line_size, int threads, bool& reused) {
  LutKey key{pattern.disk, sector_size, line_size, pattern.points};
  {
    const std::lock_guard<std::mutex> lock(cacheMutex());
    for (const auto& [k, lut] : cache()) {
      if (k == key) {
        reused = true;
        return lut;
      }
    }
  }
  reused = false;
  std::shared_ptr<const EdgeLut> lut = edgeLut(pattern, sector_size, line_size, threads);
  const std::lock_guard<std::mutex> lock(cacheMutex());
  cache().emplace_back(std::move(key), lut);
  if (cache().size() > 4) cache().pop_front();
  return lut;
}

void clearEdgeLutCache() {
  const std::lock_guard<std::mutex> lock(cacheMutex());
  cache().clear();
}

}  // namespace pipeline
