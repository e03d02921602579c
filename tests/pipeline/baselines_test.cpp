// The classic baselines against each other and against the Embree
// reference: hard-sm agrees with hard-sv away from shadow edges, pcf with a
// 1 x 1 kernel is hard-sm, accum's V is a sum of 1/N steps (and in RGBA8 of
// round(255/N)/255 steps, saturating), and accum is closer to the reference
// than any hard shadow. hard-sv's z-pass and z-fail agree wherever the eye
// is outside every volume, and z-fail (which auto picks) is right where it
// is not.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <tuple>

#include <glm/geometric.hpp>

#include "pipeline/frame/render.hpp"
#include "pipeline/geometry/light_samples.hpp"
#include "pipeline/geometry/silhouettes.hpp"
#include "pipeline/io/buffer_images.hpp"
#include "pipeline/reference/metrics.hpp"
#include "pipeline/reference/reference.hpp"
#include "pipeline/scene/camera.hpp"
#include "tests/pipeline/test_paths.hpp"

namespace {

using testing_support::defaultScene;

std::vector<float> renderV(const pipeline::Scene& scene, const std::string& technique,
                           const std::map<std::string, std::string>& set, int size) {
  pipeline::RenderOptions o;
  o.technique = technique;
  o.width = o.height = size;
  o.overrides = set;
  return pipeline::surfaceValues(*pipeline::render(scene, o).visibility[0]).pixels;
}

std::vector<float> renderV(const std::string& technique,
                           const std::map<std::string, std::string>& set = {}, int size = 96) {
  return renderV(defaultScene(), technique, set, size);
}

TEST(Baselines, ShadowMapAgreesWithShadowVolumesAwayFromEdges) {
  const auto sv = renderV("hard-sv"), sm = renderV("hard-sm");
  size_t differ = 0, shadowed = 0;
  for (size_t i = 0; i < sv.size(); ++i) {
    ASSERT_TRUE(sm[i] == 0.0f || sm[i] == 1.0f);
    differ += sv[i] != sm[i];
    shadowed += sv[i] == 0.0f;
  }
  EXPECT_GT(shadowed, 300u);
  EXPECT_LT(differ, shadowed / 5) << differ << " of " << shadowed;
}

TEST(Baselines, PcfWithOneTapIsTheHardShadowMap) {
  EXPECT_EQ(renderV("pcf", {{"kernel", "1"}}), renderV("hard-sm"));
  for (float v : renderV("pcf", {{"kernel", "3"}})) {
    const float k = v * 9.0f;
    ASSERT_EQ(k, std::round(k)) << v;  // multiples of 1/9
  }
}

TEST(Baselines, AccumulationStepsAndRgba8Quantization) {
  for (float v : renderV("accum", {{"samples", "16"}})) {
    ASSERT_EQ(v * 16.0f, std::round(v * 16.0f)) << v;
  }
  // RGBA8: each lit sample adds the byte round(255 / 16) = 16; 16 of them
  // saturate at 255, so fully lit reads 1 and k lit samples read 16k / 255.
  size_t full = 0;
  for (float v : renderV("accum", {{"samples", "16"}, {"buffer", "rgba8"}})) {
    const float byte = v * 255.0f;
    ASSERT_EQ(byte, std::round(byte));
    ASSERT_TRUE(static_cast<int>(std::round(byte)) % 16 == 0 || byte == 255.0f) << byte;
    full += byte == 255.0f;
  }
  EXPECT_GT(full, 1000u);
}

TEST(Baselines, AccumulationIsCloserToTheReferenceThanHardShadows) {
  pipeline::ReferenceOptions ro;
  ro.samples = 64;
  const pipeline::Reference ref = pipeline::computeReference(defaultScene(), 0, 96, 96, ro);
  auto rmse = [&](const std::vector<float>& v) {
    return pipeline::compareVisibility(v, ref.visibility, ref.receiver).penumbra.rmse;
  };
  const double accum = rmse(renderV("accum", {{"samples", "64"}}));
  const double sv = rmse(renderV("hard-sv"));
  const double sm = rmse(renderV("hard-sm"));
  const double pcf = rmse(renderV("pcf"));
  EXPECT_LT(accum, 0.5 * sv);
  EXPECT_LT(accum, 0.5 * sm);
  EXPECT_LT(pcf, sm);
}

}  // namespace

namespace {

// Pixels of `v` whose 8-neighbourhood (in `edge`) holds a different value.
bool nearEdge(const std::vector<float>& edge, int w, int h, int x, int y, int radius) {
  const float c = edge[static_cast<size_t>(y) * w + x];
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx) {
      const int xx = std::clamp(x + dx, 0, w - 1), yy = std::clamp(y + dy, 0, h - 1);
      if (edge[static_cast<size_t>(yy) * w + xx] != c) return true;
    }
  return false;
}

struct Agreement {
  size_t receivers = 0, differ = 0, away = 0;  // away: differing, not near an edge
  double share() const { return static_cast<double>(differ) / static_cast<double>(receivers); }
};

Agreement agreement(const std::vector<float>& v, const pipeline::Reference& ref, int radius) {
  Agreement a;
  for (int y = 0; y < ref.height; ++y) {
    for (int x = 0; x < ref.width; ++x) {
      const size_t i = static_cast<size_t>(y) * ref.width + x;
      if (!ref.receiver[i]) continue;
      ++a.receivers;
      if (v[i] == ref.visibility[i]) continue;
      ++a.differ;
      a.away += !nearEdge(ref.visibility, ref.width, ref.height, x, y, radius);
    }
  }
  return a;
}

pipeline::Reference lightCentreReference(const pipeline::Scene& scene, int size) {
  pipeline::ReferenceOptions ro;
  ro.samples = 1;
  ro.jitter = false;  // the light's centre
  return pipeline::computeReference(scene, 0, size, size, ro);
}

TEST(Baselines, HardShadowsAgreeWithTheOneSampleReferenceExceptAtSilhouettes) {
  constexpr int kSize = 128;
  const pipeline::Reference ref = lightCentreReference(defaultScene(), kSize);
  for (const auto& [technique, set, radius, max_share] :
       {std::tuple{"hard-sv", std::map<std::string, std::string>{{"mode", "zpass"}}, 1, 0.003},
        std::tuple{"hard-sv", std::map<std::string, std::string>{{"mode", "zfail"}}, 1, 0.003},
        std::tuple{"hard-sm", std::map<std::string, std::string>{}, 2, 0.01}}) {
    const Agreement a = agreement(renderV(technique, set, kSize), ref, radius);
    // Differences only at shadow boundaries (within `radius` pixels of one),
    // and few of those: sample positions and bias, not a different shadow.
    EXPECT_EQ(a.away, 0u) << technique;
    EXPECT_LT(a.share(), max_share) << technique << ": " << a.differ << " of " << a.receivers;
  }
}

TEST(Baselines, ZPassAndZFailAgreeWhereBothAreValid) {
  for (const char* scene : {"default", "teapots", "torus"}) {
    const pipeline::Scene s =
        pipeline::loadScene(testing_support::dataPath(std::string("scenes/") + scene + ".json"));
    const auto zpass = renderV(s, "hard-sv", {{"mode", "zpass"}}, 128);
    const auto zfail = renderV(s, "hard-sv", {{"mode", "zfail"}}, 128);
    size_t differ = 0;
    for (size_t i = 0; i < zpass.size(); ++i)
      differ += zpass[i] != zfail[i];
    EXPECT_EQ(differ, 0u) << scene;
    // auto is z-pass here: the eye sees the light.
    EXPECT_EQ(renderV(s, "hard-sv", {}, 128), zpass) << scene;
  }
}

// A roof between the eye and the light: the eye is in its shadow, so z-pass
// starts counting at 0 where the true count is 1 and inverts the shadow.
pipeline::Scene eyeInShadowScene() {
  const std::string box = testing_support::dataPath("meshes/box.drc");
  const std::string plane = testing_support::dataPath("meshes/plane.drc");
  return pipeline::parseScene(R"({
    "camera": {"eye": [0.0, 1.2, 1.0], "target": [0.3, 0.0, -2.0], "up": [0.0, 1.0, 0.0],
               "fov_y": 60.0, "near": 0.05, "far": 100.0},
    "lights": [{"type": "sphere", "center": [0.0, 4.0, 0.0], "radius": 0.3}],
    "objects": [
      {"name": "roof", "mesh": ")" +
                                  box + R"(", "receives": false,
       "transform": {"scale": [1.5, 0.05, 1.5], "translate": [0.0, 2.5, 0.0]}},
      {"name": "post", "mesh": ")" +
                                  box + R"(",
       "transform": {"scale": [0.15, 0.6, 0.15], "translate": [0.6, 0.6, -1.2]}},
      {"name": "ground", "mesh": ")" +
                                  plane + R"(", "casts": false,
       "transform": {"scale": 3.0}}]})",
                              "eye_in_shadow", "/");
}

TEST(Baselines, EyeInsideAShadowVolumeNeedsZFail) {
  constexpr int kSize = 96;
  const pipeline::Scene scene = eyeInShadowScene();
  const pipeline::Reference ref = lightCentreReference(scene, kSize);
  const auto zfail = renderV(scene, "hard-sv", {{"mode", "zfail"}}, kSize);
  const Agreement good = agreement(zfail, ref, 1);
  EXPECT_EQ(good.away, 0u);
  EXPECT_LT(good.share(), 0.01) << good.differ << " of " << good.receivers;
  // Both shadowed and lit ground in view, or the test would prove nothing.
  size_t lit = 0, dark = 0;
  for (size_t i = 0; i < ref.visibility.size(); ++i) {
    lit += ref.receiver[i] && ref.visibility[i] == 1.0f;
    dark += ref.receiver[i] && ref.visibility[i] == 0.0f;
  }
  EXPECT_GT(lit, good.receivers / 10);
  EXPECT_GT(dark, good.receivers / 10);
  const Agreement bad = agreement(renderV(scene, "hard-sv", {{"mode", "zpass"}}, kSize), ref, 1);
  EXPECT_GT(bad.share(), 0.3) << "z-pass should fail with the eye in shadow";
  EXPECT_EQ(renderV(scene, "hard-sv", {}, kSize), zfail);  // auto chose z-fail
}

}  // namespace

namespace {

// Marks every pixel within one pixel (its 3 x 3 neighbourhood) of the
// screen-space image of the clip-space segment c0-c1 (clipped to w > 0).
void markSegment(glm::dvec4 c0, glm::dvec4 c1, int size, std::vector<uint8_t>& mask) {
  constexpr double kMinW = 1e-6;
  if (c0.w < kMinW && c1.w < kMinW) return;
  if (c0.w < kMinW) std::swap(c0, c1);
  if (c1.w < kMinW) c1 = c0 + (c0.w - kMinW) / (c0.w - c1.w) * (c1 - c0);
  auto screen = [&](const glm::dvec4& c) {
    return glm::dvec2((c.x / c.w + 1.0) * 0.5 * size, (1.0 - c.y / c.w) * 0.5 * size);
  };
  glm::dvec2 a = screen(c0), b = screen(c1);
  // Liang-Barsky against the image grown by 2 pixels.
  double t0 = 0.0, t1 = 1.0;
  const glm::dvec2 d = b - a;
  for (int axis = 0; axis < 2; ++axis) {
    for (const double bound : {-2.0, size + 2.0}) {
      const double p = bound < 0.0 ? -d[axis] : d[axis];
      const double q = bound < 0.0 ? a[axis] - bound : bound - a[axis];
      if (p == 0.0) {
        if (q < 0.0) return;
        continue;
      }
      const double r = q / p;
      if (p < 0.0)
        t0 = std::max(t0, r);
      else
        t1 = std::min(t1, r);
    }
  }
  if (t0 > t1) return;
  const glm::dvec2 from = a + t0 * d, to = a + t1 * d;
  const double len = glm::length(to - from);
  const int steps = static_cast<int>(len / 0.5) + 1;
  for (int s = 0; s <= steps; ++s) {
    const glm::dvec2 q = from + (to - from) * (static_cast<double>(s) / steps);
    const int px = static_cast<int>(std::floor(q.x)), py = static_cast<int>(std::floor(q.y));
    for (int y = py - 1; y <= py + 1; ++y)
      for (int x = px - 1; x <= px + 1; ++x)
        if (x >= 0 && y >= 0 && x < size && y < size) mask[static_cast<size_t>(y) * size + x] = 1;
  }
}

// Pixels within a pixel of an edge (the silhouette edge and the two
// extruded ones) of a shadow-volume quad from any of `points`.
std::vector<uint8_t> nearVolumeEdges(const pipeline::Scene& scene,
                                     const std::vector<glm::dvec3>& points, int size) {
  const pipeline::Mat4 vp = pipeline::viewProjection(scene.camera, size, size);
  std::vector<uint8_t> mask(static_cast<size_t>(size) * size, 0);
  for (const pipeline::SceneObject& o : scene.objects) {
    if (!o.casts) continue;
    const pipeline::EdgeAdjacency adj = pipeline::buildEdgeAdjacency(o.mesh);
    for (const glm::dvec3& light : points) {
      const pipeline::ShadowVolumeMesh v = pipeline::shadowVolume(o.mesh, adj, light, 0.0, false);
      for (size_t q = 0; q < v.side_triangles; q += 2) {
        // Quad (b, a, a_inf, b_inf) as triangles (0, 1, 2), (0, 2, 3).
        const auto& t = v.triangles[q];
        const glm::dvec4 b = pipeline::clipCoordinates(vp, v.positions[t[0]]),
                         a = pipeline::clipCoordinates(vp, v.positions[t[1]]);
        const glm::dvec4 a_inf = pipeline::clipCoordinates(vp, v.positions[t[2]]);
        const glm::dvec4 b_inf = pipeline::clipCoordinates(vp, v.positions[v.triangles[q + 1][2]]);
        markSegment(a, b, size, mask);
        markSegment(a, a_inf, size, mask);
        markSegment(b, b_inf, size, mask);
      }
    }
  }
  return mask;
}

TEST(Baselines, AccumulationGivenTheReferenceSamplesCountsTheSameVisibleSamples) {
  constexpr int kSize = 128, kN = 16;
  const pipeline::Scene& scene = defaultScene();
  pipeline::ReferenceOptions ro;
  ro.samples = kN;
  ro.seed = 1;
  ro.fixed_samples = true;
  const pipeline::Reference ref = pipeline::computeReference(scene, 0, kSize, kSize, ro);
  const auto v = renderV("accum", {{"samples", "16"}, {"seed", "1"}}, kSize);
  const std::vector<glm::dvec3> points =
      pipeline::fixedLightSamples(scene, scene.lights[0], pipeline::stratifiedSamples(kN, 1));
  const std::vector<uint8_t> near = nearVolumeEdges(scene, points, kSize);
  // away: not near a quad edge; off_boundary: not within a pixel of a
  // change in the reference's count either (the boundary of some sample's
  // hard shadow), a far stronger condition than the quad edges, whose
  // extruded lines cross half the image (5705 of 10816 receivers at 128^2).
  size_t receivers = 0, differ = 0, away = 0, off_boundary = 0, penumbra = 0;
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      const size_t i = static_cast<size_t>(y) * kSize + x;
      if (!ref.receiver[i]) continue;
      ++receivers;
      const long counted = std::lround(v[i] * kN), traced = std::lround(ref.visibility[i] * kN);
      penumbra += traced > 0 && traced < kN;
      if (counted == traced) continue;
      ++differ;
      away += !near[i];
      off_boundary += !nearEdge(ref.visibility, kSize, kSize, x, y, 1);
    }
  }
  EXPECT_GT(penumbra, 300u);  // a real penumbra to disagree in
  EXPECT_EQ(away, 0u) << differ << " differ";
  EXPECT_EQ(off_boundary, 0u) << differ << " differ";
  // 4 of 10816 since the reference's rays leave from just off the pixel's
  // own triangle (ray_start.hpp); 43 before, most on the bunny where the
  // reference's start under the surface shadowed itself.
  EXPECT_LT(static_cast<double>(differ) / receivers, 0.001) << differ << " of " << receivers;
}

TEST(Baselines, AccumulationErrorFallsAsSamplesGrow) {
  constexpr int kSize = 64;
  pipeline::ReferenceOptions ro;
  ro.samples = 1024;
  const pipeline::Reference ref = pipeline::computeReference(defaultScene(), 0, kSize, kSize, ro);
  double previous = 1e9, first = 0.0;
  for (const char* n : {"1", "4", "16", "64"}) {
    const double rmse = pipeline::compareVisibility(renderV("accum", {{"samples", n}}, kSize),
                                                    ref.visibility, ref.receiver)
                            .penumbra.rmse;
    EXPECT_LT(rmse, previous) << "N = " << n;
    if (previous > 1e8) first = rmse;
    previous = rmse;
  }
  EXPECT_LT(previous, first / 3.0);
}

}  // namespace
