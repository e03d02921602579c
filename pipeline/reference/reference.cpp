#include "pipeline/reference/reference.hpp"

#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>

#include <embree3/rtcore.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>
#include <glm/geometric.hpp>

#include "pipeline/geometry/light_emission.hpp"
#include "pipeline/geometry/light_samples.hpp"
#include "pipeline/golden/fnv1a.hpp"
#include "pipeline/io/image_io.hpp"
#include "pipeline/reference/surface_points.hpp"
#include "pipeline/scene/camera.hpp"

namespace pipeline {
namespace {

constexpr int kCacheVersion = 1;  // bump when the computation changes

struct EmbreeScene {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<int> object_of_geometry;
  ~EmbreeScene() {
    if (scene != nullptr) rtcReleaseScene(scene);
    if (device != nullptr) rtcReleaseDevice(device);
  }
};

void embreeError(void*, RTCError code, const char* message) {
  throw std::runtime_error("Embree error " + std::to_string(static_cast<int>(code)) + ": " +
                           (message != nullptr ? message : ""));
}

// Objects with `include(object)` as one robust Embree scene.
std::unique_ptr<EmbreeScene> buildEmbree(const Scene& scene, bool casters_only) {
  auto e = std::make_unique<EmbreeScene>();
  // SSE4.2: no FMA in Embree's kernels, so the same hits on every machine.
  e->device = rtcNewDevice("isa=sse4.2");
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
    rtcCommitGeometry(g);
    const unsigned id = rtcAttachGeometry(e->scene, g);
    rtcReleaseGeometry(g);
    if (e->object_of_geometry.size() <= id) e->object_of_geometry.resize(id + 1, -1);
    e->object_of_geometry[id] = static_cast<int>(o);
  }
  rtcCommitScene(e->scene);
  return e;
}

// Fraction of the light's samples visible from p: the points `fixed` when
// given, otherwise the unit samples mapped to the light as seen from p;
// with `weights` (a textured light) the fraction of their summed weight.
float visibility(RTCScene occluders, const Light& light, const glm::dvec3& p,
                 const std::vector<glm::dvec2>& samples, const std::vector<glm::dvec3>& fixed,
                 const std::vector<double>& weights) {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  int visible = 0;
  double visible_weight = 0.0;
  for (size_t s = 0; s < samples.size(); ++s) {
    const glm::dvec3 q = fixed.empty() ? lightSamplePoint(light, p, samples[s]) : fixed[s];
    RTCRay ray{};
    ray.org_x = static_cast<float>(p.x);
    ray.org_y = static_cast<float>(p.y);
    ray.org_z = static_cast<float>(p.z);
    ray.dir_x = static_cast<float>(q.x - p.x);
    ray.dir_y = static_cast<float>(q.y - p.y);
    ray.dir_z = static_cast<float>(q.z - p.z);
    // In units of the distance to the sample: skip the point's own surface,
    // stop short of the light.
    ray.tnear = 1e-4f;
    ray.tfar = 1.0f - 1e-4f;
    ray.mask = 0xffffffffu;
    if (!weights.empty() && weights[s] == 0.0) continue;  // a black texel: no ray
    rtcOccluded1(occluders, &ctx, &ray);
    const bool lit = ray.tfar >= 0.0f;  // occluded rays come back with tfar = -inf
    visible += lit;
    if (lit && !weights.empty()) visible_weight += weights[s];
  }
  if (!weights.empty()) return static_cast<float>(visible_weight);  // they sum to 1
  return static_cast<float>(visible) / static_cast<float>(samples.size());
}

}  // namespace

Reference computeReference(const Scene& scene, int light_index, int w, int h,
                           const ReferenceOptions& options) {
  const Light& light = scene.lights.at(static_cast<size_t>(light_index));
  const std::vector<glm::dvec2> samples =
      stratifiedSamples(options.samples, options.seed, options.jitter);
  const std::vector<glm::dvec3> fixed =
      options.fixed_samples ? fixedLightSamples(scene, light, samples) : std::vector<glm::dvec3>{};
  // A textured rect light: each sample weighted by the emission under it.
  const std::vector<double> weights = emissionSampleWeights(light, samples);
  Reference ref;
  ref.width = w;
  ref.height = h;
  const size_t n = static_cast<size_t>(w) * h;
  ref.visibility.assign(n, 1.0f);
  ref.receiver.assign(n, 0);

  // Surface points: rasterized, or the camera rays' first hits.
  std::vector<glm::dvec3> position(n);
  std::vector<int32_t> object(n, -1);
  std::unique_ptr<EmbreeScene> all;
  Fnv1a key;
  key.value(kCacheVersion);
  key.value(options.primary_rays);
  key.value(options.samples);
  key.value(options.seed);
  key.value(options.jitter);
  key.value(options.fixed_samples);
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
    key.add(o.mesh.positions.data(), o.mesh.positions.size() * sizeof(glm::vec3));
    key.add(o.mesh.triangles.data(), o.mesh.triangles.size() * sizeof(o.mesh.triangles[0]));
  }
  const Mat4 vp = viewProjection(scene.camera, w, h);
  key.value(vp);
  if (!options.primary_rays) {
    const SurfacePoints sp = surfacePoints(scene, w, h, options.threads);
    position = sp.position;
    object = sp.object;
    key.add(sp.depth_keys.data(), sp.depth_keys.size() * 4);
    key.add(object.data(), object.size() * 4);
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

  const std::unique_ptr<EmbreeScene> casters = buildEmbree(scene, true);
  if (options.primary_rays) all = buildEmbree(scene, false);
  const Mat4 inv = inverse(vp);
  std::atomic<int> rows_done{0};
  std::mutex progress_mutex;  // the callback need not be thread-safe
  tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(0, h, [&](int y) {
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
          position[i] = a + static_cast<double>(hit.ray.tfar) * (b - a);
        }
        if (object[i] < 0) continue;
        ref.receiver[i] = scene.objects[static_cast<size_t>(object[i])].receives ? 1 : 0;
        ref.visibility[i] = visibility(casters->scene, light, position[i], samples, fixed, weights);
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
    ImageF img{w, h, 2, std::vector<float>(2 * n)};
    for (size_t i = 0; i < n; ++i) {
      img.pixels[2 * i] = ref.visibility[i];
      img.pixels[2 * i + 1] = ref.receiver[i];
    }
    writeExr(cache, img);
  }
  return ref;
}

}  // namespace pipeline
