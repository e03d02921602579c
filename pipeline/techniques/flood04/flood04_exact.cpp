#include "pipeline/techniques/flood04/flood04_exact.hpp"

#include <cmath>
#include <cstring>
#include <optional>

#include "pipeline/geometry/deterministic_math.hpp"
#include "pipeline/passes/cube_shadow_maps.hpp"
#include "pipeline/passes/surface_ids.hpp"
#include "pipeline/techniques/flood04/flood_frame.hpp"
#include "shaders_cpp/flood04/flood_visibility.hpp"

namespace pipeline {

namespace {

// A face's texels in double: covered, the occluder point relative to the
// light, the silhouette flag.
struct ExactMap {
  int size = 0;
  std::array<Mat4, 6> view_projection{};
  std::array<std::vector<float>, 6> depth;
  std::array<std::vector<glm::dvec3>, 6> q;
  std::array<std::vector<uint8_t>, 6> covered, silhouette;
};

ExactMap exactMap(const CubeShadowMaps& maps, const glm::dvec3& light, double gap) {
  ExactMap m;
  m.size = maps.size;
  const size_t n = static_cast<size_t>(m.size) * m.size;
  for (int f = 0; f < 6; ++f) {
    m.view_projection[f] = maps.view_projections[f];
    const Mat4 inv = inverse(maps.view_projections[f]);
    m.depth[f].resize(n);
    m.q[f].assign(n, glm::dvec3(0.0));
    m.covered[f].assign(n, 0);
    m.silhouette[f].assign(n, 0);
    for (int j = 0; j < m.size; ++j) {
      for (int i = 0; i < m.size; ++i) {
        const size_t t = static_cast<size_t>(j) * m.size + i;
        m.depth[f][t] = maps.faces[f]->depthAt(i, j);
        if (!(m.depth[f][t] < 1.0f)) continue;
        m.covered[f][t] = 1;
        m.q[f][t] = unproject(inv, i + 0.5, j + 0.5, m.depth[f][t], m.size, m.size) - light;
      }
    }
    const double limit = (1.0 + gap) * (1.0 + gap);
    for (int j = 0; j < m.size; ++j) {
      for (int i = 0; i < m.size; ++i) {
        const size_t t = static_cast<size_t>(j) * m.size + i;
        if (!m.covered[f][t]) continue;
        const double own = glm::dot(m.q[f][t], m.q[f][t]) * limit;
        bool edge = false;
        for (int dy = -1; dy <= 1 && !edge; ++dy)
          for (int dx = -1; dx <= 1 && !edge; ++dx) {
            const int u = i + dx, w = j + dy;
            if ((dx == 0 && dy == 0) || u < 0 || w < 0 || u >= m.size || w >= m.size) continue;
            const size_t nt = static_cast<size_t>(w) * m.size + u;
            edge = !m.covered[f][nt] || glm::dot(m.q[f][nt], m.q[f][nt]) > own;
          }
        m.silhouette[f][t] = edge;
      }
    }
  }
  return m;
}

int faceOf(const glm::dvec3& d) {
  const double ax = std::fabs(d.x), ay = std::fabs(d.y), az = std::fabs(d.z);
  if (ax >= ay && ax >= az) return d.x >= 0.0 ? 0 : 1;
  if (ay >= az) return d.y >= 0.0 ? 2 : 3;
  return d.z >= 0.0 ? 4 : 5;
}

// One pixel of the enlarged image: 0 no receiver, 1 outer, 2 inner; p the
// point and for an inner pixel its texel's occluder (q, silhouette).
struct ExactPixel {
  int cls = 0;
  glm::dvec3 p{0.0}, q{0.0};
  bool has_q = false, silhouette = false;
  bool processed = false;
  glm::dvec3 carried{0.0};
  double v = 1.0;
};

void classifyExact(const ExactMap& m, const glm::dvec3& light, const glm::dvec3& world,
                   ExactPixel& px) {
  const glm::dvec3 d = world - light;
  const int f = faceOf(d);
  const Mat4& vp = m.view_projection[f];
  double c[4];
  for (int r = 0; r < 4; ++r)
    c[r] = vp[r] * world.x + vp[4 + r] * world.y + vp[8 + r] * world.z + vp[12 + r];
  const double x = (c[0] / c[3] * 0.5 + 0.5) * m.size, y = (0.5 - c[1] / c[3] * 0.5) * m.size;
  const double z = c[2] / c[3] * 0.5 + 0.5;
  const int i = std::clamp(static_cast<int>(std::floor(x)), 0, m.size - 1);
  const int j = std::clamp(static_cast<int>(std::floor(y)), 0, m.size - 1);
  const size_t t = static_cast<size_t>(j) * m.size + i;
  px.p = d;
  px.cls = z <= m.depth[f][t] ? 1 : 2;
  px.v = px.cls == 2 ? 0.0 : 1.0;
  if (px.cls == 2 && m.covered[f][t]) {
    px.has_q = true;
    px.q = m.q[f][t];
    px.silhouette = m.silhouette[f][t];
  }
}

bool exactVisibility(const glm::dvec3& p, const glm::dvec3& q, double radius, bool inner,
                     double& v) {
  const shaders::FloodLine<double> line = shaders::floodLine(p, q, radius);
  if (!line.meets) return false;
  v = shaders::floodVisibility(shaders::capFraction(line.u, deterministicAtan2), inner);
  return true;
}

struct ExactImage {
  int width = 0, height = 0;
  std::vector<ExactPixel> px;
  ExactPixel* at(int x, int y) {
    if (x < 0 || y < 0 || x >= width || y >= height) return nullptr;
    return &px[static_cast<size_t>(y) * width + x];
  }
};

uint64_t boundaryExact(ExactImage& img, double radius, bool verify) {
  std::vector<size_t> start;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      ExactPixel& p = *img.at(x, y);
      if (p.cls != 2 || !p.has_q || (verify && !p.silhouette)) continue;
      bool lit = false;
      for (int dy = -1; dy <= 1 && !lit; ++dy)
        for (int dx = -1; dx <= 1 && !lit; ++dx) {
          const ExactPixel* n = img.at(x + dx, y + dy);
          lit = (dx != 0 || dy != 0) && n != nullptr && n->cls == 1;
        }
      double v = 0.0;
      if (lit && exactVisibility(p.p, p.q, radius, true, v)) {
        p.v = v;
        start.push_back(static_cast<size_t>(y) * img.width + x);
      }
    }
  }
  for (const size_t i : start) {
    img.px[i].processed = true;
    img.px[i].carried = img.px[i].q;
  }
  return start.size();
}

// One flood pass over every pixel (the same order and rule as FloodSpread);
// the number of pixels it processed.
uint64_t spreadExact(ExactImage& img, double radius) {
  struct Update {
    size_t i;
    glm::dvec3 q;
    double v;
  };
  std::vector<Update> updates;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      const ExactPixel& p = *img.at(x, y);
      if (p.processed || p.cls == 0) continue;
      const bool inner = p.cls == 2;
      bool found = false;
      Update best{static_cast<size_t>(y) * img.width + x, glm::dvec3(0.0), 0.0};
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const ExactPixel* n = img.at(x + dx, y + dy);
          if ((dx == 0 && dy == 0) || n == nullptr || !n->processed) continue;
          double v = 0.0;
          if (!exactVisibility(p.p, n->carried, radius, inner, v)) continue;
          if (!found || (inner ? v > best.v : v < best.v)) {
            found = true;
            best.v = v;
            best.q = n->carried;
          }
        }
      }
      if (found) updates.push_back(best);
    }
  }
  for (const Update& u : updates) {
    img.px[u.i].processed = true;
    img.px[u.i].carried = u.q;
    img.px[u.i].v = u.v;
  }
  return updates.size();
}

}  // namespace

void flood04ExactTwin(VisibilityPass& pass, const FloodOptions& o, double radius) {
  const glm::dvec3 light = pass.scene.lights[pass.light].center;
  const FloodFrame frame = enlargedFrame(pass, o.margin);
  PassScope maps_pass(pass.log, "shadow maps");
  const CubeShadowMaps maps = renderCubeShadowMaps(pass, light, o.maps);
  maps_pass.end();

  PassScope twin(pass.log, "exact twin (CPU, double)");
  const ExactMap m = exactMap(maps, light, o.silhouette_gap);
  const SurfaceIds ids = surfaceIds(pass.device, frame.depth, *frame.geometry);
  const Mat4 inv = inverse(frame.geometry->view_projection);
  ExactImage img{frame.width, frame.height,
                 std::vector<ExactPixel>(static_cast<size_t>(frame.width) * frame.height)};
  for (int y = 0; y < frame.height; ++y)
    for (int x = 0; x < frame.width; ++x)
      if (const std::optional<glm::dvec3> p = exactReceiverPoint(pass.scene, ids, inv, x, y))
        classifyExact(m, light, *p, *img.at(x, y));

  const uint64_t boundary = boundaryExact(img, radius, o.verify);
  uint64_t processed = boundary, added = boundary;
  int passes = 0;
  for (; passes < o.passes; ++passes) {  // as floodPasses: stop once a pass added nothing
    if (added == 0 && !o.fixed) break;
    added = spreadExact(img, radius);
    processed += added;
  }
  for (int y = 0; y < pass.geometry.height; ++y) {
    float* row = reinterpret_cast<float*>(pass.visibility.row(y));
    for (int x = 0; x < pass.geometry.width; ++x) {
      const ExactPixel& p = *img.at(x + o.margin, y + o.margin);
      if (p.cls != 0) row[x] = static_cast<float>(p.v);
    }
  }
  pass.log.count("passes_run", static_cast<uint64_t>(passes));
  pass.log.count("boundary_pixels", boundary);
  pass.log.count("pixels_processed", processed);
  twin.end({{"V", &pass.visibility, nullptr}});
}

}  // namespace pipeline
