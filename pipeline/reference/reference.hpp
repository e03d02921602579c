// The ground truth: visibility V(P) of each pixel's surface point, the
// fraction of the light P sees, by Embree 3 occlusion rays from P to N
// stratified samples on the light (light_samples.hpp; for a sphere, the disk
// facing P). Occluders are the scene's casters. P is the rasterized surface
// point (surface_points.hpp) or, in primary mode, the first hit of a camera
// ray through the pixel centre; pixels without a surface have V = 1. Rays
// leave from just off P's triangle, to the side they go (ray_start.hpp). A
// textured rect light weighs each sample by the emission under it
// (light_emission.hpp): V is the visible share of the summed weights.
// Semi-opaque casters (opacity < 1) let a ray through: their occlusion
// filter gathers its hits, and the ray sees max(0, 1 - sum of opacity x
// passes) of its sample, a pass through a caster the more of the ray's
// entries into it and exits from it (single rays, in the fast mode too).
//
// Reproducible: the device is created with a pinned ISA (SSE4.2: no FMA, the
// same arithmetic on every x86-64 machine) and the scene with
// RTC_SCENE_FLAG_ROBUST; rays are independent, so any thread count gives the
// same result. Results are cached on disk keyed by a hash of everything that
// determines them, written atomically. The fast mode trades the pinned bits
// for packets on the native ISA.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "pipeline/geometry/sample_pattern.hpp"
#include "pipeline/io/image_io.hpp"
#include "pipeline/scene/scene.hpp"

namespace pipeline {

struct ReferenceOptions {
  int samples = 1024;  // a perfect square
  uint64_t seed = 1;
  bool jitter = true;  // false: cell centres (samples = 1: the light's centre, a hard shadow)
  // The same world points for every P (light_samples.hpp fixedLightSamples,
  // what accum uses) instead of a sphere's disk facing each P.
  bool fixed_samples = false;
  // dcs08's per-pixel samples (sample_pattern.hpp) instead of `samples`:
  // pixel (x, y) traces exactly the points dcs08 counts there, weighted on a
  // textured light by the emission under each; null: the stratified set above.
  const SamplePattern* pattern = nullptr;
  bool primary_rays = false;  // P from camera rays instead of the depth buffer
  // The machine's widest ISA and rtcOccluded16 packets instead of pinned
  // SSE4.2 single rays: the same rays, hits that may differ where a ray
  // grazes an edge (FMA), so not for goldens; for timing against techniques.
  bool fast = false;
  int threads = 0;
  std::string cache_dir;                              // "" = no cache
  std::function<void(int done, int total)> progress;  // rows
};

struct Reference {
  int width = 0, height = 0;
  std::vector<float> visibility;  // row 0 at the top
  std::vector<uint8_t> receiver;  // 1: a surface of a receiving object
  std::string key;                // hex hash of the inputs
  bool from_cache = false;
};

// The form the cache and `reference --out` store: channel 0 V, channel 1
// the receiver mask (1 or 0), so `compare` counts only the receivers.
ImageF visibilityAndMask(const Reference& ref);

Reference computeReference(const Scene& scene, int light, int width, int height,
                           const ReferenceOptions& options);

}  // namespace pipeline
