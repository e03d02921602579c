#include "pipeline/techniques/flood04/flood04.hpp"

#include <algorithm>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/geometry/light_samples.hpp"
#include "pipeline/passes/cube_shadow_maps.hpp"
#include "pipeline/passes/receivers.hpp"
#include "pipeline/techniques/flood04/coverage_texture.hpp"
#include "pipeline/techniques/flood04/flood04_exact.hpp"
#include "pipeline/techniques/flood04/flood_frame.hpp"
#include "pipeline/techniques/flood04/flood_options.hpp"
#include "raster/texel.hpp"
#include "shaders_cpp/basic.hpp"
#include "shaders_cpp/flood04/flood_programs.hpp"

namespace pipeline {

const TechniqueInfo& FloodFill2004::info() const {
  static const TechniqueInfo kInfo{
      "flood04", "image-space flood fill from the hard shadow's boundary pixels",
      "Arvo, Hirvikorpi & Tyystjarvi, Approximate Soft Shadows with an Image-Space Flood-Fill "
      "Algorithm, EG 2004",
      FloodOptions::specs()};
  return kInfo;
}

namespace {

// A pixel rectangle [x0, x1) x [y0, y1); empty when x0 >= x1.
struct Rect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x0 >= x1 || y0 >= y1; }
  void add(int x, int y) {
    if (empty()) {
      *this = {x, y, x + 1, y + 1};
      return;
    }
    x0 = std::min(x0, x);
    y0 = std::min(y0, y);
    x1 = std::max(x1, x + 1);
    y1 = std::max(y1, y + 1);
  }
  Rect grown(int by, int w, int h) const {
    if (empty()) return *this;
    return {std::max(x0 - by, 0), std::max(y0 - by, 0), std::min(x1 + by, w), std::min(y1 + by, h)};
  }
};

// Two triangles over the pixels of `r` (edges on pixel boundaries, half a
// pixel from every sample) of a w x h image, in clip space.
std::vector<glm::vec4> rectQuad(const Rect& r, int w, int h) {
  auto X = [&](int x) { return 2.0f * static_cast<float>(x) / static_cast<float>(w) - 1.0f; };
  auto Y = [&](int y) { return 1.0f - 2.0f * static_cast<float>(y) / static_cast<float>(h); };
  const glm::vec4 a(X(r.x0), Y(r.y1), 0, 1), b(X(r.x1), Y(r.y1), 0, 1), c(X(r.x1), Y(r.y0), 0, 1),
      d(X(r.x0), Y(r.y0), 0, 1);
  return {a, b, c, a, c, d};
}

// Channel 3 of texel (x, y) as the format decodes it (the class, the
// processed flag).
float alphaAt(const raster::ColorSurface& s, int x, int y) {
  return raster::decodeTexel(s.format(), s.row(y) + x * raster::bytesPerPixel(s.format()))[3];
}

// The image-space buffers of the enlarged image.
struct FloodBuffers {
  std::unique_ptr<raster::ColorSurface> points, occluder;
  std::array<std::unique_ptr<raster::ColorSurface>, 2> state, v;
};

FloodBuffers makeBuffers(VisibilityPass& pass, const FloodFrame& f, const FloodOptions& o) {
  FloodBuffers b;
  auto make = [&](raster::ColorFormat format, const std::string& name) {
    auto s = std::make_unique<raster::ColorSurface>(f.width, f.height, format);
    s->clearColor(glm::vec4(0.0f));
    pass.log.noteBuffer(name, *s);
    return s;
  };
  b.points = make(o.coords, "flood points");
  b.occluder = make(o.coords, "flood occluders");
  for (int i = 0; i < 2; ++i) {
    b.state[i] = make(o.coords, "flood state " + std::to_string(i));
    b.v[i] = make(o.visibility, "flood V " + std::to_string(i));
  }
  return b;
}

// The map's silhouette texels, one R8 flag surface per face.
std::vector<std::unique_ptr<raster::ColorSurface>> mapSilhouettes(VisibilityPass& pass,
                                                                  const CubeShadowMaps& maps,
                                                                  float gap) {
  PassScope scope(pass.log, "map silhouettes");
  std::vector<std::unique_ptr<raster::ColorSurface>> flags;
  for (int f = 0; f < 6; ++f) {
    flags.push_back(std::make_unique<raster::ColorSurface>(maps.size, maps.size,
                                                           raster::ColorFormat::R8_UNORM));
    const raster::Texture coords = raster::Texture::rectangle(*maps.coords[f]);
    raster::Framebuffer fb;
    fb.color[0] = flags.back().get();
    pass.log.add(pass.device.draw(
        fb, raster::PipelineState{}, std::span<const glm::vec4>(shaders::fullScreenQuad()),
        shaders::ClipPositionVertex{}, shaders::MapSilhouettes{&coords, gap}));
    pass.log.noteBuffer("map silhouettes face " + std::to_string(f), *flags.back());
  }
  scope.end({{"silhouettes_face0", flags[0].get(), nullptr}});
  return flags;
}

// Pass 2: outer or inner, the points and the inner pixels' occluders.
void classify(VisibilityPass& pass, const FloodFrame& frame, const CubeShadowMaps& maps,
              const std::vector<std::unique_ptr<raster::ColorSurface>>& flags,
              const glm::dvec3& light, FloodBuffers& b) {
  PassScope scope(pass.log, "classification");
  std::vector<raster::Texture> depth, coords, silhouettes;
  shaders::FloodClassify fs;
  fs.depth = cubeShadowLookup(maps, light, 1, depth);
  for (int f = 0; f < 6; ++f) {
    coords.push_back(raster::Texture::rectangle(*maps.coords[f]));
    silhouettes.push_back(raster::Texture::rectangle(*flags[f]));
  }
  for (int f = 0; f < 6; ++f) {
    fs.coords[f] = &coords[f];
    fs.silhouette[f] = &silhouettes[f];
  }
  fs.bind();
  raster::PipelineState equal;
  equal.depth_stencil.depth_test = true;
  equal.depth_stencil.depth_func = raster::CompareFunc::Equal;
  raster::Framebuffer fb = frame.depth;
  fb.color[0] = b.points.get();
  fb.color[1] = b.occluder.get();
  for (size_t o = 0; o < pass.scene.objects.size(); ++o) {
    if (!pass.scene.objects[o].receives) continue;
    pass.device.labelDraws(pass.scene.objects[o].name);
    pass.log.add(pass.device.draw(
        fb, equal, std::span<const shaders::LitVertex>(frame.geometry->objects[o].corners),
        shaders::LitVertexProgram{}, fs));
  }
  pass.device.labelDraws("");
  scope.end({{"points", b.points.get(), nullptr}, {"occluders", b.occluder.get(), nullptr}});
}

// The CPU's view of what a pass made: a readback of the new state (inside
// the flood pass's time; an occlusion query would give the count, not the
// rectangle): which pixels are processed, and the counts.
struct FloodProgress {
  int width = 0, height = 0;
  std::vector<uint8_t> receiver, processed;
  uint64_t processed_total = 0, evaluated = 0, boundary = 0, boundary_unverified = 0;
  std::vector<uint64_t> new_per_pass;

  // Pixels processed in `state` that were not before, within `r`; their rectangle.
  Rect take(const raster::ColorSurface& state, const Rect& r) {
    Rect fresh;
    std::vector<int> added;
    for (int y = r.y0; y < r.y1; ++y) {
      for (int x = r.x0; x < r.x1; ++x) {
        const size_t i = static_cast<size_t>(y) * width + x;
        if (processed[i] || alphaAt(state, x, y) == 0.0f) continue;
        added.push_back(static_cast<int>(i));
        fresh.add(x, y);
      }
    }
    for (const int i : added)
      processed[i] = 1;
    processed_total += added.size();
    new_per_pass.push_back(added.size());
    return fresh;
  }
  // Receiver pixels in `r` that the spread program evaluates lines at:
  // unprocessed, with a processed neighbour.
  void countEvaluated(const Rect& r) {
    for (int y = r.y0; y < r.y1; ++y) {
      for (int x = r.x0; x < r.x1; ++x) {
        const size_t i = static_cast<size_t>(y) * width + x;
        if (!receiver[i] || processed[i]) continue;
        bool near = false;
        for (int dy = -1; dy <= 1 && !near; ++dy)
          for (int dx = -1; dx <= 1 && !near; ++dx) {
            const int u = x + dx, w = y + dy;
            near = u >= 0 && w >= 0 && u < width && w < height &&
                   processed[static_cast<size_t>(w) * width + u];
          }
        evaluated += near;
      }
    }
  }
};

FloodProgress readClasses(const FloodBuffers& b) {
  FloodProgress p;
  p.width = b.points->width();
  p.height = b.points->height();
  p.receiver.assign(static_cast<size_t>(p.width) * p.height, 0);
  p.processed.assign(p.receiver.size(), 0);
  for (int y = 0; y < p.height; ++y) {
    for (int x = 0; x < p.width; ++x) {
      const size_t i = static_cast<size_t>(y) * p.width + x;
      p.receiver[i] = alphaAt(*b.points, x, y) != 0.0f;
    }
  }
  // Boundary candidates (inner, a lit neighbour) whose occluding texel is
  // no silhouette texel: those the verification keeps from the flood
  // (whether or not their line would meet the light).
  const auto lit = [&](int u, int w) {
    return u >= 0 && w >= 0 && u < p.width && w < p.height && alphaAt(*b.points, u, w) == 1.0f;
  };
  for (int y = 0; y < p.height; ++y) {
    for (int x = 0; x < p.width; ++x) {
      if (alphaAt(*b.points, x, y) != 2.0f || alphaAt(*b.occluder, x, y) != 1.0f) continue;
      p.boundary_unverified += shaders::hasLitNeighbour(x, y, lit);
    }
  }
  return p;
}

// A byte copy of one surface into another of its size and format (a blit).
void copySurface(const raster::ColorSurface& from, raster::ColorSurface& to) {
  for (int y = 0; y < from.height(); ++y)
    std::memcpy(to.row(y), from.row(y), static_cast<size_t>(from.pitch()));
}

// Pass 3 into state[0], V[0] (then copied to the other pair, so the
// ping-pong starts equal).
Rect boundaryPass(VisibilityPass& pass, const FloodFrame& frame, const FloodBuffers& b,
                  const shaders::FloodCoverage& coverage, bool verify, FloodProgress& progress) {
  PassScope scope(pass.log, "boundary");
  const raster::Texture points = raster::Texture::rectangle(*b.points);
  const raster::Texture occluder = raster::Texture::rectangle(*b.occluder);
  shaders::FloodBoundary fs;
  fs.points = &points;
  fs.occluder = &occluder;
  fs.coverage = coverage;
  fs.verify = verify;
  raster::Framebuffer fb;
  fb.color[0] = b.state[0].get();
  fb.color[1] = b.v[0].get();
  pass.log.add(pass.device.draw(fb, raster::PipelineState{},
                                std::span<const glm::vec4>(shaders::fullScreenQuad()),
                                shaders::ClipPositionVertex{}, fs));
  copySurface(*b.state[0], *b.state[1]);
  copySurface(*b.v[0], *b.v[1]);
  const Rect fresh = progress.take(*b.state[0], {0, 0, frame.width, frame.height});
  progress.boundary = progress.processed_total;
  progress.new_per_pass.clear();
  scope.end({{"state", b.state[0].get(), nullptr}, {"V", b.v[0].get(), nullptr}});
  return fresh;
}

struct FloodRun {
  int passes = 0;
  int last = 0;  // the ping-pong pair holding the result
  std::string why;
};

// The flood's counters and notes, into the open pass of the log.
void record(VisibilityPass& pass, const FloodProgress& p, const FloodRun& run) {
  pass.log.count("passes_run", static_cast<uint64_t>(run.passes));
  pass.log.count("boundary_pixels", p.boundary);
  pass.log.count("boundary_candidates_not_silhouette", p.boundary_unverified);
  pass.log.count("pixels_processed", p.processed_total);
  pass.log.count("pixels_evaluated", p.evaluated);
  pass.log.note("stop", run.why);
  pass.log.note("new_pixels_per_pass", floodPassList(p.new_per_pass));
}

// The flood-fill passes, ping-pong between the two pairs.
FloodRun floodPasses(VisibilityPass& pass, const FloodFrame& frame, const FloodBuffers& b,
                     const shaders::FloodCoverage& coverage, const FloodOptions& o, Rect fresh,
                     FloodProgress& progress) {
  PassScope scope(pass.log, "flood fill");
  const raster::Texture points = raster::Texture::rectangle(*b.points);
  std::array<raster::Texture, 2> state{raster::Texture::rectangle(*b.state[0]),
                                       raster::Texture::rectangle(*b.state[1])};
  std::array<raster::Texture, 2> v{raster::Texture::rectangle(*b.v[0]),
                                   raster::Texture::rectangle(*b.v[1])};
  const Rect whole{0, 0, frame.width, frame.height};
  FloodRun run;
  int src = 0;
  for (int k = 0; k < o.passes; ++k) {
    if (fresh.empty() && !o.fixed) break;
    const Rect r = o.skip ? fresh.grown(1, frame.width, frame.height) : whole;
    const int dst = 1 - src;
    // Pixels outside r are the same in both pairs only if the last pass's
    // new pixels are copied over: r holds them (it grows from them).
    progress.countEvaluated(r);
    if (!r.empty()) {
      shaders::FloodSpread fs;
      fs.points = &points;
      fs.state = &state[src];
      fs.visibility = &v[src];
      fs.coverage = coverage;
      raster::Framebuffer fb;
      fb.color[0] = b.state[dst].get();
      fb.color[1] = b.v[dst].get();
      const std::vector<glm::vec4> quad = rectQuad(r, frame.width, frame.height);
      pass.log.add(pass.device.draw(fb, raster::PipelineState{}, std::span<const glm::vec4>(quad),
                                    shaders::ClipPositionVertex{}, fs));
      fresh = progress.take(*b.state[dst], r);
    } else {
      fresh = Rect{};
      progress.new_per_pass.push_back(0);
    }
    src = dst;
    run.passes = k + 1;
  }
  run.why = floodStopNote(o, progress.new_per_pass);
  run.last = src;
  record(pass, progress, run);
  scope.end({{"state", b.state[src].get(), nullptr}, {"V", b.v[src].get(), nullptr}});
  return run;
}

}  // namespace

void FloodFill2004::computeVisibility(VisibilityPass& pass) const {
  const FloodOptions o =
      FloodOptions::parse(pass.params, pass.geometry.width, pass.geometry.height);
  const Light& light = pass.scene.lights[pass.light];
  const double radius = sphereRadius(light);
  if (o.exact) {
    flood04ExactTwin(pass, o, radius);
    return;
  }
  const FloodFrame frame = enlargedFrame(pass, o.margin);

  PassScope maps_pass(pass.log, "occluder maps");
  const CubeShadowMaps maps = renderCubeShadowMaps(pass, light.center, o.maps, &o.coords);
  maps_pass.end({{"coords_face0", maps.coords[0].get(), maps.faces[0].get()}});
  const auto flags = mapSilhouettes(pass, maps, o.silhouette_gap);

  FloodBuffers b = makeBuffers(pass, frame, o);
  classify(pass, frame, maps, flags, light.center, b);

  std::unique_ptr<raster::ColorSurface> table;
  std::optional<raster::Texture> table_texture;
  shaders::FloodCoverage coverage;
  coverage.radius = static_cast<float>(radius);
  if (o.table) {
    table = floodCoverageTable(o.table_size, o.table_format, pass.device.config().precision);
    pass.log.noteBuffer("coverage texture", *table);
    table_texture = raster::Texture::tex2D(*table);
    coverage.table = &*table_texture;
    coverage.bilinear = o.table_bilinear;
  }
  FloodProgress progress = readClasses(b);
  const Rect fresh = boundaryPass(pass, frame, b, coverage, o.verify, progress);
  const FloodRun run = floodPasses(pass, frame, b, coverage, o, fresh, progress);

  PassScope resolve(pass.log, "resolve");
  const raster::Texture v = raster::Texture::rectangle(*b.v[run.last]);
  drawReceivers(pass, pass.visibility, raster::PipelineState{},
                shaders::FloodResolve{&v, o.margin});
  resolve.end({{"V", &pass.visibility, nullptr}});
}

}  // namespace pipeline
