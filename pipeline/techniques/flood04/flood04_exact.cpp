#include "pipeline/techniques/flood04/flood04_exact.hpp"

#include <cmath>
#include <cstring>
#include <optional>

#include "pipeline/geometry/deterministic_math.hpp"
#include "pipeline/passes/cube_shadow_maps.hpp"
#include "pipeline/passes/surface_ids.hpp"
#include "pipeline/techniques/flood04/flood_frame.hpp"
#include "shaders_cpp/flood04/flood_visibility.hpp"
#include "shaders_cpp/shadow_map.hpp"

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
    const auto texel = [&](int i, int j) {
      const size_t t = static_cast<size_t>(j) * m.size + i;
      return std::pair{m.covered[f][t] != 0, m.q[f][t]};
    };
    for (int j = 0; j < m.size; ++j)
      for (int i = 0; i < m.size; ++i)
        m.silhouette[f][static_cast<size_t>(j) * m.size + i] =
            shaders::silhouetteTexel(i, j, m.size, gap, texel);
  }
  return m;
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
  const shaders::CubeMapPoint<double> c =
      shaders::cubeMapPoint(m.view_projection, m.size, light, world);
  const int f = c.face;
  const int i = std::clamp(static_cast<int>(std::floor(c.x)), 0, m.size - 1);
  const int j = std::clamp(static_cast<int>(std::floor(c.y)), 0, m.size - 1);
  const size_t t = static_cast<size_t>(j) * m.size + i;
  px.p = world - light;
  px.cls = c.depth <= m.depth[f][t] ? 1 : 2;
  px.v = px.cls == 2 ? 0.0 : 1.0;
  if (px.cls == 2 && m.covered[f][t]) {
    px.has_q = true;
    px.q = m.q[f][t];
    px.silhouette = m.silhouette[f][t];
  }
}

// V through q in double with the analytic cap; false when the line misses.
bool exactVisibility(const glm::dvec3& p, const glm::dvec3& q, double radius, bool inner,
                     double& v) {
  const shaders::FloodLine<double> line = shaders::floodLine(p, q, radius);
  if (!line.meets) return false;
  v = shaders::floodVisibility(shaders::capFraction(line.u, deterministicAtan2), inner);
  return true;
}

// The enlarged image's pixels, row-major; at() is null off the image.
struct ExactImage {
  int width = 0, height = 0;
  std::vector<ExactPixel> px;
  ExactPixel* at(int x, int y) {
    if (x < 0 || y < 0 || x >= width || y >= height) return nullptr;
    return &px[static_cast<size_t>(y) * width + x];
  }
};

// The boundary rule of FloodBoundary in double: processes the boundary
// pixels (all at once, after every pixel was judged); their number.
uint64_t boundaryExact(ExactImage& img, double radius, bool verify) {
  std::vector<size_t> start;
  const auto lit = [&](int u, int w) {
    const ExactPixel* n = img.at(u, w);
    return n != nullptr && n->cls == 1;
  };
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      ExactPixel& p = *img.at(x, y);
      if (p.cls != 2 || !p.has_q || (verify && !p.silhouette)) continue;
      double v = 0.0;
      if (shaders::hasLitNeighbour(x, y, lit) && exactVisibility(p.p, p.q, radius, true, v)) {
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
// the number of pixels it processed. `evaluated` counts the unprocessed
// receiver pixels that evaluated lines (every one beside a processed pixel:
// the full-screen count, as with skip_unchanged=false).
uint64_t spreadExact(ExactImage& img, double radius, uint64_t& evaluated) {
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
      bool found = false, near = false;
      Update best{static_cast<size_t>(y) * img.width + x, glm::dvec3(0.0), 0.0};
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const ExactPixel* n = img.at(x + dx, y + dy);
          if ((dx == 0 && dy == 0) || n == nullptr || !n->processed) continue;
          near = true;
          double v = 0.0;
          if (!exactVisibility(p.p, n->carried, radius, inner, v)) continue;
          if (!found || (inner ? v > best.v : v < best.v)) {
            found = true;
            best.v = v;
            best.q = n->carried;
          }
        }
      }
      evaluated += near;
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
  uint64_t processed = boundary, added = boundary, evaluated = 0;
  std::vector<uint64_t> new_per_pass;
  for (int k = 0; k < o.passes; ++k) {  // as floodPasses: stop once a pass added nothing
    if (added == 0 && !o.fixed) break;
    added = spreadExact(img, radius, evaluated);
    processed += added;
    new_per_pass.push_back(added);
  }
  for (int y = 0; y < pass.geometry.height; ++y) {
    float* row = reinterpret_cast<float*>(pass.visibility.row(y));
    for (int x = 0; x < pass.geometry.width; ++x) {
      const ExactPixel& p = *img.at(x + o.margin, y + o.margin);
      if (p.cls != 0) row[x] = static_cast<float>(p.v);
    }
  }
  pass.log.count("passes_run", new_per_pass.size());
  pass.log.count("boundary_pixels", boundary);
  pass.log.count("pixels_processed", processed);
  pass.log.count("pixels_evaluated", evaluated);
  pass.log.note("stop", floodStopNote(o, new_per_pass));
  pass.log.note("new_pixels_per_pass", floodPassList(new_per_pass));
  twin.end({{"V", &pass.visibility, nullptr}});
}

}  // namespace pipeline
