#include "pipeline/reference/reference.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <utility>

#include <embree3/rtcore.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>
#include <glm/geometric.hpp>

#include "pipeline/frame/frame_id.hpp"
#include "pipeline/geometry/light_emission.hpp"
#include "pipeline/geometry/light_samples.hpp"
#include "pipeline/golden/fnv1a.hpp"
#include "pipeline/io/image_io.hpp"
#include "pipeline/reference/ray_start.hpp"
#include "pipeline/reference/surface_points.hpp"
#include "pipeline/scene/camera.hpp"
#include "pipeline/scene/input_error.hpp"

namespace pipeline {
namespace {

// Bump when the computation changes. 2: rays leave from rayStart
// (ray_start.hpp); 3: semi-opaque casters let rays through.
constexpr int kCacheVersion = 3;

struct EmbreeScene {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<int> object_of_geometry;
  ~EmbreeScene() {
    if (scene != nullptr) rtcReleaseScene(scene);
    if (device != nullptr) rtcReleaseDevice(device);
  }
};

// One shadow ray's hits on semi-opaque casters, gathered by their occlusion
// filter (which lets the ray go on through them); Embree hands the context
// back to the filter, so it is the first member.
struct SemiOpaqueHit {
  unsigned geometry = 0, triangle = 0;
  float t = 0.0f;  // the hit distance (the filter sees it as the ray's tfar)
};
struct OpacityContext {
  RTCIntersectContext ctx;
  std::vector<SemiOpaqueHit> hits;
};

void gatherSemiOpaqueHit(const RTCFilterFunctionNArguments* args) {
  auto* c = reinterpret_cast<OpacityContext*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    c->hits.push_back({RTCHitN_geomID(args->hit, args->N, i), RTCHitN_primID(args->hit, args->N, i),
                       RTCRayN_tfar(args->ray, args->N, i)});
    args->valid[i] = 0;  // not an occlusion: traversal goes on
  }
}

void embreeError(void*, RTCError code, const char* message) {
  throw std::runtime_error("Embree error " + std::to_string(static_cast<int>(code)) + ": " +
                           (message != nullptr ? message : ""));
}

// Objects with `include(object)` as one robust Embree scene.
std::unique_ptr<EmbreeScene> buildEmbree(const Scene& scene, bool casters_only, bool fast) {
  auto e = std::make_unique<EmbreeScene>();
  // SSE4.2: no FMA in Embree's kernels, so the same hits on every machine;
  // fast: the machine's widest ISA (its hits may differ in the last bit).
  e->device = rtcNewDevice(fast ? "" : "isa=sse4.2");
  if (e->device == nullptr) throw std::runtime_error("Embree: cannot create a device");
  rtcSetDeviceErrorFunction(e->device, embreeError, nullptr);
  e->scene = rtcNewScene(e->device);
  rtcSetSceneFlags(e->scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(e->scene, RTC_BUILD_QUALITY_HIGH);
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    const SceneObject& obj = scene.objects[o];
    if (casters_only && !obj.casts) continue;
    RTCGeometry g = rtcNewGeometry(e->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v =
        static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                    3 * sizeof(float), obj.mesh.positions.size()));
    std::memcpy(v, obj.mesh.positions.data(), obj.mesh.positions.size() * 3 * sizeof(float));
    auto* idx = static_cast<uint32_t*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t),
                                obj.mesh.triangles.size()));
    std::memcpy(idx, obj.mesh.triangles.data(), obj.mesh.triangles.size() * 3 * sizeof(uint32_t));
    if (casters_only && obj.opacity < 1.0)
      rtcSetGeometryOccludedFilterFunction(g, gatherSemiOpaqueHit);
    rtcCommitGeometry(g);
    const unsigned id = rtcAttachGeometry(e->scene, g);
    rtcReleaseGeometry(g);
    if (e->object_of_geometry.size() <= id) e->object_of_geometry.resize(id + 1, -1);
    e->object_of_geometry[id] = static_cast<int>(o);
  }
  rtcCommitScene(e->scene);
  return e;
}

// The start of the shadow rays of a point on triangle t of scene object o.
RayStart startOn(const Scene& scene, int object, int triangle, const glm::dvec3& p) {
  const TriangleMesh& m = scene.objects[static_cast<size_t>(object)].mesh;
  const auto& t = m.triangles[static_cast<size_t>(triangle)];
  return rayStart(m.positions[t[0]], m.positions[t[1]], m.positions[t[2]], p);
}

// The light's sample points: world points that never depend on the surface
// point (a rect or point light, or the fixed set), or a sphere's disk
// samples, mapped once and turned to face each point.
class SampleSet {
 public:
  SampleSet(const Light& light, const std::vector<glm::dvec2>& samples,
            std::vector<glm::dvec3> fixed, const std::vector<double>& weights,
            const SamplePattern* pattern)
      : light_(light),
        fixed_(std::move(fixed)),
        weights_(weights),
        pattern_(pattern),
        count_(pattern != nullptr ? static_cast<size_t>(pattern->size()) : samples.size()) {
    if (pattern_ != nullptr) {
      if (hasEmission(light))
        grid_ = std::make_unique<shaders::EmissionGrid<double>>(emissionGrid(light));
      return;
    }
    const bool facing = light.type == LightType::Sphere && light.radius > 0.0;
    if (fixed_.empty() && !facing) {
      for (const glm::dvec2& u : samples)
        fixed_.push_back(lightSamplePoint(light, glm::dvec3(0.0), u));
    }
    if (fixed_.empty()) {
      for (const glm::dvec2& u : samples)
        disk_.push_back(concentricDisk(u));
    }
  }
  size_t size() const { return count_; }
  DiskFrame frame(const RayStart& start) const {
    return disk_.empty() ? DiskFrame{} : diskFrameFacing(light_, start.point);
  }
  glm::dvec3 point(size_t s, const DiskFrame& frame) const {
    return disk_.empty() ? fixed_[s] : diskPoint(light_, frame, disk_[s]);
  }
  // The points for pixel (x, y), as seen from the start, and their weights
  // (the set's own, or with a pattern on a textured light the emission
  // under each pixel's point, normalised; empty: unweighted). False when a
  // pattern's points all lie on dark texels: V = 1 there, as dcs08 has it.
  bool atPixel(int x, int y, const RayStart& start, std::vector<glm::dvec3>& points,
               std::vector<double>& weights) const {
    points.clear();
    weights.clear();
    if (pattern_ == nullptr) {
      weights = weights_;
      const DiskFrame f = frame(start);
      for (size_t s = 0; s < count_; ++s)
        points.push_back(point(s, f));
      return true;
    }
    double total = 0.0;
    for (int s = 0; s < pattern_->size(); ++s) {
      const glm::dvec2 q = pattern_->pointAt(s, x, y);
      points.push_back(patternWorldPoint(light_, start.point, q));
      if (grid_ != nullptr) {
        weights.push_back(emissionDensity(*grid_, q));
        total += weights.back();
      }
    }
    if (grid_ == nullptr) return true;
    if (!(total > 0.0)) return false;
    for (double& w : weights)
      w /= total;
    return true;
  }

 private:
  const Light& light_;
  std::vector<glm::dvec3> fixed_;
  std::vector<DiskSample> disk_;
  const std::vector<double>& weights_;
  const SamplePattern* pattern_;
  size_t count_;
  std::unique_ptr<shaders::EmissionGrid<double>> grid_;  // a pattern on a textured light
};

// Origin, direction and extent of the ray from the start to sample point q:
// the origin is off the surface already (tnear 0), the ray stops short of
// the light.
struct ShadowRay {
  glm::vec3 org, dir;
  static constexpr float kTnear = 0.0f, kTfar = 1.0f - 1e-4f;
};

ShadowRay shadowRay(const RayStart& start, const glm::dvec3& q) {
  const glm::vec3 o = rayOrigin(start, q);
  return {o, glm::vec3(q - glm::dvec3(o))};
}

RTCRay embreeRay(const ShadowRay& r) {
  RTCRay ray{};
  ray.org_x = r.org.x;
  ray.org_y = r.org.y;
  ray.org_z = r.org.z;
  ray.dir_x = r.dir.x;
  ray.dir_y = r.dir.y;
  ray.dir_z = r.dir.z;
  ray.tnear = ShadowRay::kTnear;
  ray.tfar = ShadowRay::kTfar;
  ray.mask = 0xffffffffu;
  return ray;
}

// V from how much of each sample was seen (0 or 1 past opaque casters, the
// transmittance past semi-opaque ones): the share of the count, or of the
// summed weights of a textured light (they sum to 1).
float shareVisible(const std::vector<double>& weights, const std::vector<double>& seen) {
  if (!weights.empty()) {
    double visible_weight = 0.0;
    for (size_t s = 0; s < seen.size(); ++s)
      if (seen[s] != 0.0) visible_weight += weights[s] * seen[s];
    return static_cast<float>(visible_weight);
  }
  double visible = 0.0;  // a whole number wherever every caster is opaque
  for (double l : seen)
    visible += l;
  return static_cast<float>(visible) / static_cast<float>(seen.size());
}

// The transmittance past the semi-opaque hits of one ray: each caster's
// opacity times the times the ray passes through it (the more of its
// entries and its exits, so that a ray leaving from inside counts one),
// summed and saturated: max(0, 1 - sum), dcs08's 1 - Sat(D) in exact opacity.
// A crossing is counted once however many times it is reported: a spatial
// split of the high-quality build can report one triangle twice, and a ray
// through a shared edge both of its triangles, at the same distance.
double transmittance(const Scene& scene, const std::vector<int>& object_of_geometry,
                     std::vector<SemiOpaqueHit>& hits, const glm::vec3& dir) {
  std::sort(hits.begin(), hits.end(), [](const SemiOpaqueHit& a, const SemiOpaqueHit& b) {
    return a.geometry != b.geometry ? a.geometry < b.geometry : a.t < b.t;
  });
  double opacity = 0.0;
  for (size_t i = 0; i < hits.size();) {
    const SceneObject& o = scene.objects[static_cast<size_t>(object_of_geometry[hits[i].geometry])];
    int entries = 0, exits = 0;
    size_t k = i;
    float last_t = -1.0f;
    int last_side = 0;
    for (; k < hits.size() && hits[k].geometry == hits[i].geometry; ++k) {
      const auto& t = o.mesh.triangles[hits[k].triangle];
      const glm::dvec3 a(o.mesh.positions[t[0]]), b(o.mesh.positions[t[1]]),
          c(o.mesh.positions[t[2]]);
      const int side = glm::dot(glm::cross(b - a, c - a), glm::dvec3(dir)) < 0.0 ? -1 : 1;
      const bool same = side == last_side && hits[k].t - last_t <= 1e-6f * std::max(1.0f, last_t);
      last_t = hits[k].t;
      last_side = side;
      if (same) continue;
      (side < 0 ? entries : exits) += 1;
    }
    opacity += o.opacity * std::max(entries, exits);
    i = k;
  }
  return std::max(0.0, 1.0 - opacity);
}

// Which samples the start sees, one rtcOccluded1 per ray (the pinned mode).
void traceSingle(RTCScene occluders, const std::vector<double>& weights, const RayStart& start,
                 const std::vector<glm::dvec3>& points, std::vector<double>& lit) {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  for (size_t s = 0; s < lit.size(); ++s) {
    lit[s] = 0;
    if (!weights.empty() && weights[s] == 0.0) continue;  // a dark sample: no ray
    const ShadowRay r = shadowRay(start, points[s]);
    RTCRay ray = embreeRay(r);
    rtcOccluded1(occluders, &ctx, &ray);
    lit[s] = ray.tfar >= 0.0f ? 1.0 : 0.0;  // occluded rays come back with tfar = -inf
  }
}

// The same rays through semi-opaque casters, one at a time (their filter
// gathers one ray's hits): 0 where an opaque caster stops the ray, else
// the transmittance past the semi-opaque ones.
void traceTransmitted(const EmbreeScene& casters, const Scene& scene,
                      const std::vector<double>& weights, const RayStart& start,
                      const std::vector<glm::dvec3>& points, std::vector<double>& seen) {
  OpacityContext c;
  rtcInitIntersectContext(&c.ctx);
  for (size_t s = 0; s < seen.size(); ++s) {
    seen[s] = 0.0;
    if (!weights.empty() && weights[s] == 0.0) continue;
    const ShadowRay r = shadowRay(start, points[s]);
    RTCRay ray = embreeRay(r);
    c.hits.clear();
    rtcOccluded1(casters.scene, &c.ctx, &ray);
    if (ray.tfar >= 0.0f) seen[s] = transmittance(scene, casters.object_of_geometry, c.hits, r.dir);
  }
}

// The same rays sixteen at a time (rtcOccluded16; the fast mode).
void tracePackets(RTCScene occluders, const std::vector<double>& weights, const RayStart& start,
                  const std::vector<glm::dvec3>& points, std::vector<double>& lit) {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  for (size_t s0 = 0; s0 < lit.size(); s0 += 16) {
    alignas(64) RTCRay16 rays{};
    alignas(64) int valid[16] = {};
    for (size_t k = 0; k < 16 && s0 + k < lit.size(); ++k) {
      if (!weights.empty() && weights[s0 + k] == 0.0) continue;
      const ShadowRay r = shadowRay(start, points[s0 + k]);
      rays.org_x[k] = r.org.x;
      rays.org_y[k] = r.org.y;
      rays.org_z[k] = r.org.z;
      rays.dir_x[k] = r.dir.x;
      rays.dir_y[k] = r.dir.y;
      rays.dir_z[k] = r.dir.z;
      rays.tnear[k] = ShadowRay::kTnear;
      rays.tfar[k] = ShadowRay::kTfar;
      rays.mask[k] = 0xffffffffu;
      valid[k] = -1;
    }
    rtcOccluded16(valid, occluders, &ctx, &rays);
    for (size_t k = 0; k < 16 && s0 + k < lit.size(); ++k)
      lit[s0 + k] = valid[k] != 0 && rays.tfar[k] >= 0.0f ? 1.0 : 0.0;
  }
}

// The part of the cache key every mode shares: the options, the light (and
// a pattern's points and emission), the image size and the casters.
Fnv1a inputsKey(const Scene& scene, const Light& light, const ReferenceOptions& options,
                const std::vector<double>& weights, int w, int h) {
  Fnv1a key;
  key.value(kCacheVersion);
  key.value(options.primary_rays);
  key.value(options.samples);
  key.value(options.seed);
  key.value(options.jitter);
  key.value(options.fixed_samples);
  key.value(options.fast);
  if (options.pattern != nullptr) {
    const SamplePattern& p = *options.pattern;
    if (hasEmission(light)) {
      const shaders::EmissionGrid<double> grid = emissionGrid(light);
      key.add(grid.density.data(), grid.density.size() * sizeof(double));
      key.add(grid.xs.data(), grid.xs.size() * sizeof(double));
      key.add(grid.ys.data(), grid.ys.size() * sizeof(double));
    }
    key.value(p.tile);
    key.add(p.points.data(), p.points.size() * sizeof(glm::vec2));
    key.add(p.transforms.data(), p.transforms.size() * sizeof(glm::vec4));
  }
  key.value(w);
  key.value(h);
  key.value(light.type);
  key.value(light.center);
  key.value(light.radius);
  key.value(light.half_u);
  key.value(light.half_v);
  if (!weights.empty()) key.add(weights.data(), weights.size() * sizeof(double));
  for (const SceneObject& o : scene.objects) {
    key.value(o.casts);
    key.value(o.receives);
    if (o.opacity < 1.0) key.value(o.opacity);  // opaque scenes keep their keys
    key.add(o.mesh.positions.data(), o.mesh.positions.size() * sizeof(glm::vec3));
    key.add(o.mesh.triangles.data(), o.mesh.triangles.size() * sizeof(o.mesh.triangles[0]));
  }
  return key;
}

}  // namespace

ImageF visibilityAndMask(const Reference& ref) {
  ImageF img{ref.width, ref.height, 2, std::vector<float>(2 * ref.visibility.size())};
  for (size_t i = 0; i < ref.visibility.size(); ++i) {
    img.pixels[2 * i] = ref.visibility[i];
    img.pixels[2 * i + 1] = ref.receiver[i] ? 1.0f : 0.0f;
  }
  return img;
}

Reference computeReference(const Scene& scene, int light_index, int w, int h,
                           const ReferenceOptions& options) {
  const Light& light = scene.lights.at(static_cast<size_t>(light_index));
  const std::vector<glm::dvec2> samples =
      stratifiedSamples(options.samples, options.seed, options.jitter);
  std::vector<glm::dvec3> fixed =
      options.fixed_samples ? fixedLightSamples(scene, light, samples) : std::vector<glm::dvec3>{};
  // A textured rect light: each sample weighted by the emission under it
  // (with a pattern, by the emission under each pixel's points instead).
  const std::vector<double> weights =
      options.pattern != nullptr ? std::vector<double>{} : emissionSampleWeights(light, samples);
  Reference ref;
  ref.width = w;
  ref.height = h;
  const size_t n = static_cast<size_t>(w) * h;
  ref.visibility.assign(n, 1.0f);
  ref.receiver.assign(n, 0);

  // Surface points: rasterized, or the camera rays' first hits.
  std::vector<glm::dvec3> position(n);
  std::vector<int32_t> object(n, -1);
  std::vector<int32_t> triangle(n, -1);
  std::unique_ptr<EmbreeScene> all;
  Fnv1a key = inputsKey(scene, light, options, weights, w, h);
  const Mat4 vp = viewProjection(scene.camera, w, h);
  key.value(vp);
  if (!options.primary_rays) {
    const SurfacePoints sp = surfacePoints(scene, w, h, options.threads);
    position = sp.position;
    object = sp.object;
    triangle = sp.triangle;
    key.add(sp.depth_keys.data(), sp.depth_keys.size() * 4);
    key.add(object.data(), object.size() * 4);
    key.add(triangle.data(), triangle.size() * 4);
  }
  char hex[32];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(key.h));
  ref.key = hex;

  const std::string cache =
      options.cache_dir.empty() ? "" : options.cache_dir + "/reference-" + ref.key + ".exr";
  std::error_code ec;
  if (!cache.empty() && std::filesystem::is_regular_file(cache, ec)) {
    const ImageF img = readImageF(cache);
    if (img.width == w && img.height == h && img.channels == 2) {
      for (size_t i = 0; i < n; ++i) {
        ref.visibility[i] = img.pixels[2 * i];
        ref.receiver[i] = img.pixels[2 * i + 1] != 0.0f ? 1 : 0;
      }
      ref.from_cache = true;
      return ref;
    }
  }

  const std::unique_ptr<EmbreeScene> casters = buildEmbree(scene, true, options.fast);
  if (options.primary_rays) all = buildEmbree(scene, false, options.fast);
  const SampleSet set(light, samples, std::move(fixed), weights, options.pattern);
  // Semi-opaque casters: single rays whose filter gathers their hits, in
  // the fast mode too (a packet's lanes would share one context).
  const bool semi_opaque = scene.hasSemiOpaqueCaster();
  const Mat4 inv = inverse(vp);
  std::atomic<int> rows_done{0};
  std::mutex progress_mutex;  // the callback need not be thread-safe
  tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(0, h, [&](int y) {
      std::vector<double> lit(set.size());
      std::vector<glm::dvec3> points;
      std::vector<double> pixel_weights;
      RTCIntersectContext ctx;
      rtcInitIntersectContext(&ctx);
      for (int x = 0; x < w; ++x) {
        const size_t i = static_cast<size_t>(y) * w + x;
        if (options.primary_rays) {
          const glm::dvec3 a = unproject(inv, x + 0.5, y + 0.5, 0.0, w, h);
          const glm::dvec3 b = unproject(inv, x + 0.5, y + 0.5, 1.0, w, h);
          RTCRayHit hit{};
          hit.ray.org_x = static_cast<float>(a.x);
          hit.ray.org_y = static_cast<float>(a.y);
          hit.ray.org_z = static_cast<float>(a.z);
          hit.ray.dir_x = static_cast<float>(b.x - a.x);
          hit.ray.dir_y = static_cast<float>(b.y - a.y);
          hit.ray.dir_z = static_cast<float>(b.z - a.z);
          hit.ray.tnear = 0.0f;
          hit.ray.tfar = 1.0f;
          hit.ray.mask = 0xffffffffu;
          hit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
          rtcIntersect1(all->scene, &ctx, &hit);
          if (hit.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;
          object[i] = all->object_of_geometry[hit.hit.geomID];
          triangle[i] = static_cast<int32_t>(hit.hit.primID);
          position[i] = a + static_cast<double>(hit.ray.tfar) * (b - a);
        }
        if (object[i] < 0) continue;
        ref.receiver[i] = scene.objects[static_cast<size_t>(object[i])].receives ? 1 : 0;
        const RayStart start = startOn(scene, object[i], triangle[i], position[i]);
        if (!set.atPixel(x, y, start, points, pixel_weights)) continue;  // V stays 1
        if (semi_opaque)
          traceTransmitted(*casters, scene, pixel_weights, start, points, lit);
        else if (options.fast)
          tracePackets(casters->scene, pixel_weights, start, points, lit);
        else
          traceSingle(casters->scene, pixel_weights, start, points, lit);
        ref.visibility[i] = shareVisible(pixel_weights, lit);
      }
      const int done = ++rows_done;
      if (options.progress) {
        const std::lock_guard<std::mutex> lock(progress_mutex);
        options.progress(done, h);
      }
    });
  });

  if (!cache.empty()) {
    std::filesystem::create_directories(options.cache_dir);
    writeExr(cache, visibilityAndMask(ref), {{kFrameAttribute, frameId(scene, light_index, w, h)}});
  }
  return ref;
}

}  // namespace pipeline
